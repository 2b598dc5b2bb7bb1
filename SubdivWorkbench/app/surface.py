"""``SubdivSurface``: the proxy of a ``Mesh::FeaturePython`` whose Mesh is a subdivision surface.

The class and module names are stored in documents: keep ``SubdivWorkbench.app.surface.SubdivSurface``.

Properties (group):
  Source (Cage)              optional link: Part shape with planar polygon faces, Mesh feature or
                             another SubdivSurface; while set, the stored cage mirrors it
  CagePoints, CageFaceSizes, CageFaceIndices (Cage)
                             the stored cage (local coordinates), used when there is no Source
  HoleFaces (Cage)           cage face numbers that are holes (kept in the topology, not shown)
  WeldTolerance (Cage)       points of a Source closer than this become one (0: automatic)
  Scheme, Levels, Limit, BoundaryMode, CreaseMethod, DefaultKnotSpacing (Subdivision)
  KnotSpacings, Sharpness (Edges)
                             ``{"i-j": "value"}`` by cage edge (see :mod:`.edgedata`)
  CornerSharpness (Vertices) ``{"i": "value"}`` by cage vertex (kept while the vertex exists)
  Status (Status)            read-only: counts, time, notes, last error

A recompute builds the core :class:`Cage`, reuses the cached :class:`Plan` when the topology and
options are unchanged (a cage-point edit only re-applies its sparse steps), and hands the points
and the cached triangles to ``Mesh.Mesh``. A failure keeps the previous Mesh, writes the reason to
``Status`` and the report view, and raises so FreeCAD marks the object invalid.
"""

import hashlib
import json
import time
import warnings

import numpy as np

import FreeCAD

from ..core import BOUNDARY_MODES, CREASE_METHODS, CageError, available_schemes, make_subdivider
from ..core.schemes._sharp import visible_faces
from ..core.schemes.base import check_levels
from . import compat, convert, edgedata, failure, preferences, progress, viewing
from . import proxy as _proxy
from .proxy import StoredState, set_enum, set_if_changed

TYPE = "SubdivSurface"
STATE_VERSION = 1
#: the default of the MaxLevels preference (:func:`max_levels` is the limit in force)
MAX_LEVELS = preferences.DEFAULTS["MaxLevels"][1]
#: the default of the OutputPointLimit preference (the largest output a recompute makes, points;
#: the core's own limit applies too)
MAX_OUTPUT_POINTS = preferences.DEFAULTS["OutputPointLimit"][1]
#: the default of the ProgressPoints preference (show progress above this many output points)
PROGRESS_POINTS = preferences.DEFAULTS["ProgressPoints"][1]

#: schemes that read knot spacings, and those that read edge / corner sharpness; the other
#: values are ignored (a note in Status says so, the view colours only what is used)
KNOT_SCHEMES = ("nurss-quadratic", "nurss-cubic")
SHARPNESS_SCHEMES = ("catmull-clark", "loop")


def max_levels():
    """The highest Levels a surface accepts (the MaxLevels preference)."""
    return preferences.max_levels()


def uses_knots(scheme):
    return str(scheme) in KNOT_SCHEMES


def uses_sharpness(scheme):
    return str(scheme) in SHARPNESS_SCHEMES

_T = compat.QT_TRANSLATE_NOOP
PROPERTIES = (
    # type, name, group, tooltip
    ("App::PropertyLink", "Source", "Cage",
     _T("App::Property", "Part shape (planar polygon faces), Mesh or SubdivSurface used as cage")),
    ("App::PropertyVectorList", "CagePoints", "Cage", _T("App::Property", "Cage points")),
    ("App::PropertyIntegerList", "CageFaceSizes", "Cage",
     _T("App::Property", "Number of points of each cage face")),
    ("App::PropertyIntegerList", "CageFaceIndices", "Cage",
     _T("App::Property", "Point indices of the cage faces, face after face")),
    ("App::PropertyIntegerList", "HoleFaces", "Cage",
     _T("App::Property", "Cage faces (by number) kept in the topology but left out of the Mesh")),
    ("App::PropertyFloat", "WeldTolerance", "Cage",
     _T("App::Property", "Source points closer than this are merged (0: automatic)")),
    ("App::PropertyEnumeration", "Scheme", "Subdivision",
     _T("App::Property", "Subdivision scheme")),
    ("App::PropertyIntegerConstraint", "Levels", "Subdivision",
     _T("App::Property", "Number of subdivision levels")),
    ("App::PropertyBool", "Limit", "Subdivision",
     _T("App::Property", "Push the points onto the limit surface")),
    ("App::PropertyEnumeration", "BoundaryMode", "Subdivision",
     _T("App::Property", "How open boundaries are treated")),
    ("App::PropertyEnumeration", "CreaseMethod", "Subdivision",
     _T("App::Property", "Rule for semi-sharp creases")),
    ("App::PropertyFloat", "DefaultKnotSpacing", "Subdivision",
     _T("App::Property", "Knot spacing of edges without their own value")),
    ("App::PropertyMap", "KnotSpacings", "Edges",
     _T("App::Property", "Knot spacing by cage edge 'i-j' (interval at i; 0 = crease)")),
    ("App::PropertyMap", "Sharpness", "Edges",
     _T("App::Property", "Crease sharpness by cage edge 'i-j' (inf = sharp crease)")),
    ("App::PropertyMap", "CornerSharpness", "Vertices",
     _T("App::Property", "Corner sharpness by cage vertex 'i' (inf = sharp corner)")),
    ("App::PropertyString", "Status", "Status",
     _T("App::Property", "Counts, time and the last error of the recompute")),
    ("App::PropertyString", "CageNumbering", "Cage",
     _T("App::Property", "How the cage from a Source is numbered (empty: before 'vertexes')")),
)

#: how cages from Part sources are numbered now (:func:`convert.cage_data_from_shape`): by the
#: shape's own vertex order. Objects saved before it have no ``CageNumbering`` (read as "").
CAGE_NUMBERING = "vertexes"


def setup_properties(obj, defaults=None):
    """Add the properties ``obj`` lacks (new objects, documents from older versions)."""
    defaults = defaults or {}
    have = set(obj.PropertiesList)
    for kind, name, group, tip in PROPERTIES:
        if name not in have:
            obj.addProperty(kind, name, group, tip)
            if name in defaults:
                continue
            if name == "Levels":
                obj.Levels = (2, 0, max_levels(), 1)
            elif name == "Limit":
                obj.Limit = True
            elif name == "DefaultKnotSpacing":
                obj.DefaultKnotSpacing = 1.0
    set_enum(obj, "Scheme", available_schemes(), "catmull-clark")
    set_enum(obj, "BoundaryMode", list(BOUNDARY_MODES), BOUNDARY_MODES[0])
    set_enum(obj, "CreaseMethod", list(CREASE_METHODS), CREASE_METHODS[0])
    level, top = int(obj.Levels), max_levels()
    obj.Levels = (min(max(level, 0), top), 0, top, 1)
    obj.setEditorMode("Status", 1)          # read-only
    obj.setEditorMode("CageNumbering", 2)   # hidden
    _proxy.add_digest_property(obj)
    for name, value in defaults.items():
        setattr(obj, name, value)


class SubdivSurface(StoredState):
    """Proxy of a subdivision-surface feature (``Mesh::FeaturePython``)."""

    TYPE = TYPE
    STATE_VERSION = STATE_VERSION

    def __init__(self, obj, **defaults):
        self.Type = TYPE
        self._state_error = None
        obj.Proxy = self
        setup_properties(obj, defaults)
        obj.CageNumbering = CAGE_NUMBERING
        self._reset()

    def _reset(self):
        self._cache_key = None
        self._plan = None
        self._handover = None             # convert.MeshHandover of the cached plan's output
        self._triangles = None            # its triangles and facet neighbours (live preview)
        self._neighbours = None
        self._hidden_faces = 0
        self._positions = None
        #: how many times a Plan was built (tests check that point edits reuse it)
        self.plan_builds = 0

    # ---- state: JSON-safe, validated: proxy.StoredState ------------------------------------
    def onDocumentRestored(self, obj):
        """Checks and migrations of restored documents live here, in one place."""
        error = getattr(self, "_state_error", "the stored proxy state could not be read "
                                              "(not JSON, tampered with or from another program)")
        self._reset()
        wrong = _proxy.wrong_type(obj, "Mesh::FeaturePython")
        if wrong:                                # not ours to set up: refuse, say so
            self._state_error = wrong
            _proxy.report_state_error(obj, f"Error: {wrong}")
            return
        had_digest = "CageDigest" in obj.PropertiesList
        self._state_error = error
        level = int(obj.Levels) if "Levels" in obj.PropertiesList else 0
        old_numbering = "CageNumbering" not in obj.PropertiesList
        setup_properties(obj)
        problems = [error] if error else []
        bad_cage = _proxy.digest_problem(obj) if had_digest else None
        if bad_cage:
            self._cage_error = bad_cage
            problems.append(bad_cage + "; set the cage again (set_cage) or restore a good file")
        else:
            notes = self._renumber_restored(obj) if old_numbering and not error else []
            problems += [n for n in notes if n.startswith("the cage could not")]
            notes = [n for n in notes if n not in problems]
            if notes and not problems:
                set_if_changed(obj, "Status", "; ".join(notes))
            if not had_digest or not obj.CageDigest or old_numbering:
                obj.CageDigest = _proxy.cage_digest(obj)     # the cage as it is now (renumbered)
        if not 0 <= level <= max_levels():
            problems.append(f"Levels {level} in the file is outside 0..{max_levels()}; "
                            f"set to {obj.Levels}")
        if problems:
            text = "Error: " + "; ".join(problems)
            set_if_changed(obj, "Status", text)
            FreeCAD.Console.PrintError(f"{obj.Label}: {text}\n")
        attach_view_provider(obj)

    def _renumber_restored(self, obj):
        """A document saved before Part sources were numbered by their vertex order: renumber
        the stored cage now, while it still matches the restored Source, so that the
        per-edge values follow their edges by position (:func:`follow_renumbering`). Returns
        notes (values that could not be placed are among them: :func:`follow_renumbering`
        warns about them too) or the reason the Source could not be read."""
        if obj.Source is None or convert.source_kind(obj.Source) != "shape":
            obj.CageNumbering = CAGE_NUMBERING
            return []
        try:
            tol = obj.WeldTolerance if obj.WeldTolerance > 0 else None
            points, faces = convert.cage_data_from_object(obj.Source, tol)
            points = convert.to_local(points, obj.Placement)
            notes = follow_renumbering(obj, points, faces)
            self._store_cage(obj, points, faces)
        except Exception as exc:         # reported; the next recompute tries again
            return [f"the cage could not be renumbered on opening: {exc}"]
        return notes

    def onChanged(self, obj, prop):
        if prop in _proxy.CAGE_PROPERTIES:
            doc = getattr(obj, "Document", None)
            if doc is not None and not getattr(doc, "Restoring", False):
                self._cage_error = None          # a new cage was set: the old doubt is gone
            _proxy.update_digest(obj, prop)

    # ---- recompute ---------------------------------------------------------------------------
    def execute(self, obj):
        start = time.perf_counter()
        try:
            if getattr(self, "_state_error", None):
                raise CageError(f"not recomputed: {self._state_error}; recreate the object")
            if getattr(self, "_cage_error", None) and obj.Source is None:
                stored_cage(obj)                  # its own message when the lists disagree
                raise CageError(f"not recomputed: {self._cage_error}")
            cage, notes = self.build_cage(obj)
            notes += self._ignored_notes(obj, cage)
            pos, reused = self._compute(obj, cage)
            mesh = self._handover.mesh(pos)
            error = None
        except Exception as exc:
            error = failure.report(obj, exc, lambda text: set_if_changed(obj, "Status", text))
        if error is not None:          # reported once (see app/failure.py)
            raise error from None
        self._positions = pos
        mesh.Placement = obj.Placement
        obj.Mesh = mesh
        took = time.perf_counter() - start
        text = (f"{obj.Scheme}, {obj.Levels} levels{', limit' if obj.Limit else ''}: "
                f"cage {cage.n_vertices} points / {cage.n_faces} faces -> {len(pos)} points, "
                f"{len(self._handover.triangles)} triangles in {took:.3f} s"
                f"{f' ({self._hidden_faces} hole faces left out)' if self._hidden_faces else ''}"
                f"{' (stencils reused)' if reused else ''}")
        set_if_changed(obj, "Status", "; ".join([text] + notes))
        viewing.succeeded(self)

    def _ignored_notes(self, obj, cage):
        """Notes on per-edge values the scheme does not read; each new one goes to the report
        view once (not at every recompute), all of them to Status."""
        notes = []
        scheme = str(obj.Scheme)
        if not uses_knots(scheme) and len(obj.KnotSpacings):
            notes.append(f"{len(obj.KnotSpacings)} knot spacings are ignored by {scheme} "
                         f"(only {' and '.join(KNOT_SCHEMES)} read them)")
        sharp = len(obj.Sharpness) + len(obj.CornerSharpness)
        if not uses_sharpness(scheme) and sharp:
            notes.append(f"{sharp} sharpness values are ignored by {scheme} (only "
                         f"{' and '.join(SHARPNESS_SCHEMES)} read them"
                         f"{'; use zero knot spacings for creases' if uses_knots(scheme) else ''})")
        told = getattr(self, "_told", set())
        for note in notes:
            if note not in told:
                FreeCAD.Console.PrintWarning(f"{obj.Label}: {note}\n")
        self._told = set(notes)
        return notes

    def build_cage(self, obj):
        """``(Cage, notes)`` from the Source or the stored cage with the per-edge values."""
        notes = []
        if obj.Source is not None:
            check_source_chain(obj)               # before the stored cage can be overwritten
            tol = obj.WeldTolerance if obj.WeldTolerance > 0 else None
            points, faces = convert.cage_data_from_object(obj.Source, tol)
            points = convert.to_local(points, obj.Placement)
            notes += follow_renumbering(obj, points, faces)
            self._store_cage(obj, points, faces)
        else:
            points, faces = stored_cage(obj)
        base = dict(boundary=obj.BoundaryMode, crease_method=obj.CreaseMethod,
                    default_knot=obj.DefaultKnotSpacing)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            bare = convert.make_cage(points, faces, **base)
        sharp, stale_s = edgedata.resolve(obj.Sharpness, bare, "Sharpness")
        knots, stale_k = edgedata.resolve(obj.KnotSpacings, bare, "KnotSpacings")
        corners, stale_c = edgedata.resolve_vertices(obj.CornerSharpness, bare, "CornerSharpness")
        for name, stale in (("Sharpness", stale_s), ("KnotSpacings", stale_k),
                            ("CornerSharpness", stale_c)):
            if stale:
                kept = {k: v for k, v in dict(getattr(obj, name)).items() if k not in stale}
                setattr(obj, name, kept)
                where = "vertices" if name == "CornerSharpness" else "edges"
                note = (f"{len(stale)} {name} values on {where} no longer in the cage were removed "
                        f"({', '.join(sorted(stale)[:6])}{' ...' if len(stale) > 6 else ''})")
                notes.append(note)
                FreeCAD.Console.PrintWarning(f"{obj.Label}: {note}\n")
        holes = sorted({int(f) for f in obj.HoleFaces})
        if any(not 0 <= f < bare.n_faces for f in holes):
            gone = [f for f in holes if not 0 <= f < bare.n_faces]
            holes = [f for f in holes if 0 <= f < bare.n_faces]
            obj.HoleFaces = holes
            note = (f"{len(gone)} HoleFaces no longer in the cage were removed "
                    f"({', '.join(map(str, gone[:6]))}{' ...' if len(gone) > 6 else ''})")
            notes.append(note)
            FreeCAD.Console.PrintWarning(f"{obj.Label}: {note}\n")
        if bare.point_map is not None and (bare.point_map < 0).any():
            notes.append(f"{int((bare.point_map < 0).sum())} unused cage points ignored")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")       # unused points: the note above says so
            cage = convert.make_cage(points, faces, sharpness=sharp, knots=knots,
                                     corner_sharpness=corners, holes=holes, **base) \
                if (sharp or knots or corners or holes) else bare
        return cage, notes

    def _store_cage(self, obj, points, faces):
        sizes = [len(f) for f in faces]
        flat = [int(v) for f in faces for v in f]
        if list(obj.CageFaceSizes) != sizes:
            obj.CageFaceSizes = sizes
        if list(obj.CageFaceIndices) != flat:
            obj.CageFaceIndices = flat
        old = np.array([tuple(p) for p in obj.CagePoints], dtype=float).reshape(-1, 3)
        if old.shape != points.shape or not np.allclose(old, points, rtol=0, atol=1e-12):
            obj.CagePoints = [FreeCAD.Vector(*p) for p in points.tolist()]

    def _compute(self, obj, cage):
        """Output points (and whether the cached plan was reused)."""
        levels = check_levels(obj.Levels, max_levels(), "Levels")
        key = topology_key(obj, cage)
        reused = key == self._cache_key and self._plan is not None
        if not reused:
            # the previous plan stays until the new one is complete: a cancel keeps it usable
            sub = make_subdivider(obj.Scheme)
            n = sub.estimate(cage, levels)
            limit = preferences.output_point_limit()
            if n > limit:
                raise CageError(f"output size: {levels} levels would make {n:,} points, above "
                                f"the workbench limit of {limit:,} (Edit > Preferences > "
                                f"Subdivision); lower Levels")
            text = compat.translate("SubdivWorkbench", "Subdividing") + f" {obj.Label}"
            with progress.task(text, levels + 1,
                               show=n > preferences.get("ProgressPoints")) as step, \
                    warnings.catch_warnings():
                warnings.simplefilter("ignore")       # the core's notes: _ignored_notes says them
                plan = sub.plan(cage, levels, limit=bool(obj.Limit), progress=step)
                result = plan.result
                visible = visible_faces(result)           # holes and boundary mode "none"
                step(levels + 1)
                triangles, neighbours = convert.drop_faces(
                    result.topology, result.triangles(), convert.fan_neighbours(result.topology),
                    visible)
            self._handover = convert.MeshHandover(triangles, neighbours, result.n_vertices)
            self._triangles, self._neighbours = triangles, neighbours
            self._hidden_faces = int(len(visible) - visible.sum())
            self._plan = plan
            self._cache_key = key
            self.plan_builds += 1
        pos = self._plan.positions(cage.points)[0]     # the mesh takes no normals
        return pos, reused

    # ---- for other features -------------------------------------------------------------------
    def output_cage(self, obj):
        """The refined surface as a polygon :class:`Cage` (local coordinates)."""
        if self._plan is None or self._positions is None:
            cage, _ = self.build_cage(obj)
            self._positions, _ = self._compute(obj, cage)
        return self._plan.result.with_points(self._positions)

    def cage(self, obj):
        """The current control cage (with its per-edge values), built from the properties."""
        return self.build_cage(obj)[0]


def attach_view_provider(obj):
    """Give ``obj`` the cage view provider when the GUI is up and it has none (documents made
    headless have no saved view provider); deferred until the restore has finished."""
    viewing.attach(obj, TYPE, deferred=True)


def _attach_now(obj):
    """Attach at once (a restored document whose deferred attach has not run yet)."""
    viewing.attach(obj, TYPE)


def source_chain(obj):
    """The objects reached from ``obj`` by ``Source`` / ``Surface`` links, in order; raises
    :class:`CageError` naming the loop when the chain comes back to an object already in it
    (a surface that is its own Source, or a cycle through others)."""
    def ident(o):
        return (getattr(getattr(o, "Document", None), "Name", None), getattr(o, "Name", id(o)))

    chain, seen = [obj], {ident(obj)}
    current = obj
    while True:
        nxt = None
        for name in ("Source", "Surface"):
            if name in getattr(current, "PropertiesList", ()):
                nxt = getattr(current, name)
                if nxt is not None:
                    break
        if nxt is None:
            return chain
        if ident(nxt) in seen:
            names = " -> ".join(getattr(o, "Label", "?") for o in chain + [nxt])
            raise CageError(f"Source link loop ({names}): a surface cannot use its own output "
                            f"as cage; the stored cage is kept, unset Source or pick another")
        chain.append(nxt)
        seen.add(ident(nxt))
        current = nxt
        if len(chain) > 10_000:
            raise CageError("Source chain longer than 10,000 links")


def check_source_chain(obj):
    source_chain(obj)


def stored_cage(obj):
    """``(points (n, 3), faces)`` of the stored cage; raises :class:`CageError` when broken."""
    points = np.array([tuple(p) for p in obj.CagePoints], dtype=float).reshape(-1, 3)
    sizes = [int(s) for s in obj.CageFaceSizes]
    flat = [int(v) for v in obj.CageFaceIndices]
    if not sizes:
        raise CageError("no cage: set Source, or CagePoints and the cage faces")
    bad = [i for i, s in enumerate(sizes) if s < 3]
    if bad:
        raise CageError(f"CageFaceSizes must be >= 3; faces {bad[:8]} are smaller")
    if sum(sizes) != len(flat):
        raise CageError(f"CageFaceSizes add up to {sum(sizes)} but CageFaceIndices has "
                        f"{len(flat)} entries")
    out = [i for i in flat if not 0 <= i < len(points)]
    if out:
        raise CageError(f"CageFaceIndices out of range 0..{len(points) - 1}: {out[:8]}")
    offsets = np.zeros(len(sizes) + 1, dtype=np.int64)
    np.cumsum(sizes, out=offsets[1:])
    return points, (offsets, np.array(flat, dtype=np.int64))


def follow_renumbering(obj, points, faces):
    """Keep per-edge, per-vertex and per-face values on the same cage elements when the cage
    from the Source is numbered differently from the stored one; returns notes.

    The numbering counts as changed when the faces (as point numbers, in order) differ from the
    stored cage's, or when the object was saved before Part sources were numbered by their own
    vertex order (no ``CageNumbering``). Then each key follows the element found at the same
    place in the stored cage (:func:`edgedata.remap`); a value whose element is not found is
    removed and reported, never moved to another element. Otherwise (the same faces: points
    moved, the source was edited or rotated) the keys stay."""
    notes = []
    old_numbering = obj.CageNumbering
    if old_numbering != CAGE_NUMBERING:
        obj.CageNumbering = CAGE_NUMBERING
    values = {"Sharpness": ("edge", dict(obj.Sharpness)),
              "KnotSpacings": ("edge", dict(obj.KnotSpacings)),
              "CornerSharpness": ("vertex", dict(obj.CornerSharpness)),
              "HoleFaces": ("face", [int(f) for f in obj.HoleFaces])}
    if not any(mapping for _, mapping in values.values()):
        return notes
    try:
        old_points, (offsets, flat) = stored_cage(obj)
    except CageError:
        return notes                        # nothing stored yet: the keys use the new numbers
    new_sizes = np.array([len(f) for f in faces], dtype=np.int64)
    same_faces = np.array_equal(np.diff(offsets), new_sizes) and \
        np.array_equal(flat, np.fromiter((v for f in faces for v in f), np.int64,
                                         int(new_sizes.sum())))
    part_source = convert.source_kind(obj.Source) == "shape"
    if same_faces and (old_numbering == CAGE_NUMBERING or not part_source):
        return notes
    old_faces = [tuple(flat[a:b].tolist()) for a, b in zip(offsets[:-1], offsets[1:])]
    pts = np.asarray(points, dtype=float)
    size = float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0))) if len(pts) else 0.0
    tol = max(float(obj.WeldTolerance), 1e-6 * size, 1e-9)
    moved, lost = edgedata.remap(old_points, old_faces, pts, faces, values, tol)
    changed = 0
    for name, (kind, mapping) in values.items():
        new = moved[name]
        if (list(mapping) if kind == "face" else dict(mapping)) != new:
            setattr(obj, name, new)
            changed += 1
        if lost[name]:
            note = (f"{len(lost[name])} {name} values whose cage element is no longer found "
                    f"where it was were removed ({', '.join(sorted(lost[name])[:6])}"
                    f"{' ...' if len(lost[name]) > 6 else ''})")
            notes.append(note)
            FreeCAD.Console.PrintWarning(f"{obj.Label}: {note}\n")
    if changed:
        notes.append("cage renumbered: per-edge, vertex and face values followed their "
                     "elements by position")
    return notes


def topology_key(obj, cage):
    """What the cached Plan depends on: everything but the point positions."""
    h = hashlib.blake2b(digest_size=16)
    h.update(np.ascontiguousarray(cage.face_offsets, dtype=np.int64).tobytes())
    h.update(np.ascontiguousarray(cage.face_indices, dtype=np.int64).tobytes())
    h.update(np.ascontiguousarray(cage.edge_sharpness).tobytes())
    h.update(np.ascontiguousarray(cage.edge_knots).tobytes())
    h.update(np.ascontiguousarray(cage.vertex_sharpness).tobytes())
    h.update(np.ascontiguousarray(cage.face_holes, dtype=bool).tobytes())
    h.update(json.dumps([obj.Scheme, int(obj.Levels), bool(obj.Limit), cage.boundary,
                         cage.crease_method, cage.default_knot, cage.n_vertices]).encode())
    return h.hexdigest()


def is_subdiv_surface(obj):
    proxy = getattr(obj, "Proxy", None)
    return getattr(proxy, "Type", None) == TYPE
