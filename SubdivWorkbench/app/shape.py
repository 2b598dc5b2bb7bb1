"""``SubdivShape``: the proxy of a ``Part::FeaturePython`` whose Shape is the B-rep of a limit
surface (B-spline faces, sewn; a solid for closed cages; see :mod:`.brep`).

The class and module names are stored in documents: keep ``SubdivWorkbench.app.shape.SubdivShape``.

Properties (group):
  Surface (Source)           optional link to a SubdivSurface: its cage, per-edge values, scheme and
                             placement are used, and the shape follows it on recompute
  CagePoints, CageFaceSizes, CageFaceIndices (Cage)
                             a cage given directly (used when there is no Surface)
  Scheme, BoundaryMode, Depth, MakeSolid (B-rep)
  Tolerance, AngularTolerance (B-rep)
                             the largest distance to the limit surface (document units; 0 = 1e-4
                             of the cage size) and normal deviation (degrees) the faces may have:
                             the corner cells are made as small as needed (``Depth`` is then the
                             upper bound), Loop faces are fitted until within (see
                             :mod:`.brep_fit`); ``Status`` reports the maxima achieved per region
  KnotSpacings, Sharpness (Edges)   ``{"i-j": "value"}`` for the direct cage
  Status (Status)            read-only: counts, time, continuity at irregular vertices, last error

A failed recompute keeps the previous Shape, writes the reason to ``Status`` and the report view,
and raises, so FreeCAD marks the object invalid.
"""

import time
import warnings

import numpy as np


from ..core import BOUNDARY_MODES, CageError
from ..core.schemes.base import check_levels
from . import brep_fit, compat, convert, edgedata, failure, preferences, progress, viewing
from . import proxy as _proxy
from .proxy import StoredState, set_enum, set_if_changed

TYPE = "SubdivShape"
STATE_VERSION = 1
SCHEMES = ("catmull-clark", "nurss-cubic", "doo-sabin", "nurss-quadratic", "loop")
MAX_DEPTH = 6

_T = lambda context, text: text        # noqa: E731 - QT_TRANSLATE_NOOP without the import cost
PROPERTIES = (
    ("App::PropertyLink", "Surface", "Source",
     _T("App::Property", "SubdivSurface whose limit surface becomes this shape")),
    ("App::PropertyVectorList", "CagePoints", "Cage", _T("App::Property", "Cage points")),
    ("App::PropertyIntegerList", "CageFaceSizes", "Cage",
     _T("App::Property", "Number of points of each cage face")),
    ("App::PropertyIntegerList", "CageFaceIndices", "Cage",
     _T("App::Property", "Point indices of the cage faces, face after face")),
    ("App::PropertyEnumeration", "Scheme", "B-rep", _T("App::Property", "Subdivision scheme")),
    ("App::PropertyEnumeration", "BoundaryMode", "B-rep",
     _T("App::Property", "How open boundaries are treated")),
    ("App::PropertyIntegerConstraint", "Depth", "B-rep",
     _T("App::Property", "Levels below the cage at which extraordinary corners are cut off "
                         "(higher: smaller approximated corner cells)")),
    ("App::PropertyFloat", "Tolerance", "B-rep",
     _T("App::Property", "Largest distance of the faces to the limit surface (document units; "
                         "0 = 1e-4 of the cage size)")),
    ("App::PropertyFloat", "AngularTolerance", "B-rep",
     _T("App::Property", "Largest normal deviation in degrees (G1 across smooth edges)")),
    ("App::PropertyBool", "MakeSolid", "B-rep",
     _T("App::Property", "Make a solid when the surface is closed")),
    ("App::PropertyMap", "KnotSpacings", "Edges",
     _T("App::Property", "Knot spacing by cage edge 'i-j' (direct cage)")),
    ("App::PropertyMap", "Sharpness", "Edges",
     _T("App::Property", "Crease sharpness by cage edge 'i-j' (direct cage; inf = sharp)")),
    ("App::PropertyString", "Status", "Status",
     _T("App::Property", "Counts, time, continuity and the last error of the recompute")),
)


def setup_properties(obj):
    have = set(obj.PropertiesList)
    for kind, name, group, tip in PROPERTIES:
        if name not in have:
            obj.addProperty(kind, name, group, tip)
            if name == "Depth":
                obj.Depth = (preferences.get("BrepDepth"), 1, MAX_DEPTH, 1)
            elif name == "MakeSolid":
                obj.MakeSolid = True
            elif name == "AngularTolerance":
                obj.AngularTolerance = brep_fit.DEFAULT_ANGLE
    set_enum(obj, "Scheme", SCHEMES, SCHEMES[0])
    set_enum(obj, "BoundaryMode", BOUNDARY_MODES, BOUNDARY_MODES[0])
    obj.setEditorMode("Status", 1)
    show_used_properties(obj)
    _proxy.add_digest_property(obj)


def check_depth(depth):
    """``Depth`` as an int in 1..MAX_DEPTH (a tampered file may hold anything)."""
    depth = check_levels(depth, MAX_DEPTH, "Depth")
    if depth < 1:
        raise CageError(f"Depth must be in 1..{MAX_DEPTH}, got {depth}")
    return depth


#: cages smaller than this (model units) are below what OCCT's tolerances can sew
MIN_CAGE_SIZE = 1e-5


#: what a SubdivShape linked to a surface takes from it (hidden in the property view then)
FROM_SURFACE = ("CagePoints", "CageFaceSizes", "CageFaceIndices", "Scheme", "BoundaryMode",
                "KnotSpacings", "Sharpness")


def show_used_properties(obj):
    """Hide the direct-cage properties while a Surface is linked (2 = hidden), show them else."""
    mode = 2 if getattr(obj, "Surface", None) is not None else 0
    for name in FROM_SURFACE:
        if name in obj.PropertiesList and obj.getEditorMode(name) != (["Hidden"] if mode else []):
            obj.setEditorMode(name, mode)


class SubdivShape(StoredState):
    """Proxy of a B-rep limit-surface feature (``Part::FeaturePython``)."""

    def __init__(self, obj):
        self.Type = TYPE
        self._state_error = None
        self.info = None
        obj.Proxy = self
        setup_properties(obj)

    TYPE = TYPE
    STATE_VERSION = STATE_VERSION

    def _reset(self):
        self.info = None

    # ---- state: JSON-safe, validated: proxy.StoredState ------------------------------------
    def onDocumentRestored(self, obj):
        error = getattr(self, "_state_error", None)
        self.info = None
        wrong = _proxy.wrong_type(obj, "Part::FeaturePython")
        if wrong:
            self._state_error = wrong
            _proxy.report_state_error(obj, f"Error: {wrong}")
            return
        had_digest = "CageDigest" in obj.PropertiesList
        depth = int(obj.Depth) if "Depth" in obj.PropertiesList else 3
        setup_properties(obj)
        problems = [error] if error else []
        if not 1 <= depth <= MAX_DEPTH:
            problems.append(f"Depth {depth} in the file is outside 1..{MAX_DEPTH}; set to 3")
            obj.Depth = (3, 1, MAX_DEPTH, 1)
        else:
            obj.Depth = (depth, 1, MAX_DEPTH, 1)
        bad_cage = _proxy.digest_problem(obj) if had_digest else None
        if bad_cage:
            self._cage_error = bad_cage
            problems.append(bad_cage)
        elif not had_digest or not obj.CageDigest:
            obj.CageDigest = _proxy.cage_digest(obj)
        if problems:
            _proxy.report_state_error(obj, "Error: " + "; ".join(problems))
        viewing.attach(obj, TYPE, deferred=True)

    def onChanged(self, obj, prop):
        if prop == "Surface":
            show_used_properties(obj)
        if prop in _proxy.CAGE_PROPERTIES:
            doc = getattr(obj, "Document", None)
            if doc is not None and not getattr(doc, "Restoring", False):
                self._cage_error = None
            _proxy.update_digest(obj, prop)

    # ---- recompute ---------------------------------------------------------------------------
    def execute(self, obj):
        start = time.perf_counter()
        try:
            if getattr(self, "_state_error", None):
                raise CageError(f"not recomputed: {self._state_error}; recreate the object")
            if getattr(self, "_cage_error", None) and obj.Surface is None:
                raise CageError(f"not recomputed: {self._cage_error}")
            depth = check_depth(obj.Depth)
            if obj.Surface is not None:
                from .surface import check_source_chain
                check_source_chain(obj)
            cage, scheme = self.cage(obj)
            text = compat.translate("SubdivWorkbench", "B-rep of") + f" {obj.Label}"
            with progress.task(text, 1) as step:      # the dialog shows after ~1 s only
                shape, info = _build(cage, scheme, depth, bool(obj.MakeSolid),
                                     float(obj.Tolerance), float(obj.AngularTolerance),
                                     progress=step)
            error = None
        except Exception as exc:
            error = failure.report(obj, exc, lambda text: set_if_changed(obj, "Status", text))
        if error is not None:          # reported once (see app/failure.py)
            raise error from None
        shape.Placement = obj.Placement
        obj.Shape = shape
        self.info = info
        text = brep_fit.status_text(info, time.perf_counter() - start)
        set_if_changed(obj, "Status", text)
        viewing.succeeded(self)

    def cage(self, obj):
        """``(Cage in document coordinates, scheme)`` from the linked surface or the stored cage."""
        src = obj.Surface
        if src is not None:
            proxy = getattr(src, "Proxy", None)
            if getattr(proxy, "Type", None) != "SubdivSurface":
                raise CageError(f"{src.Label} is not a SubdivSurface")
            cage = proxy.cage(src)
            pts = convert_points(cage.points, src.Placement)
            scheme = str(src.Scheme)
            if scheme not in SCHEMES:
                raise CageError(f"B-rep of the {scheme} scheme is not supported; use one of "
                                f"{', '.join(SCHEMES)}")
            return cage.with_points(pts), scheme
        points = np.array([tuple(p) for p in obj.CagePoints], dtype=float).reshape(-1, 3)
        sizes = [int(s) for s in obj.CageFaceSizes]
        flat = [int(v) for v in obj.CageFaceIndices]
        if not sizes:
            raise CageError("no cage: link a SubdivSurface, or set CagePoints and the cage faces")
        if sum(sizes) != len(flat) or min(sizes) < 3:
            raise CageError("CageFaceSizes and CageFaceIndices do not describe polygons")
        if any(not 0 <= i < len(points) for i in flat):
            raise CageError(f"CageFaceIndices out of range 0..{len(points) - 1}")
        offsets = np.zeros(len(sizes) + 1, dtype=np.int64)
        np.cumsum(sizes, out=offsets[1:])
        faces = (offsets, np.array(flat, dtype=np.int64))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            bare = convert.make_cage(points, faces, boundary=obj.BoundaryMode)
            sharp, _ = edgedata.resolve(obj.Sharpness, bare, "Sharpness")
            knots, _ = edgedata.resolve(obj.KnotSpacings, bare, "KnotSpacings")
            cage = convert.make_cage(points, faces, boundary=obj.BoundaryMode, sharpness=sharp,
                                     knots=knots) if (sharp or knots) else bare
        return cage, str(obj.Scheme)


def _build(cage, scheme, depth, solid, tolerance=0.0, angular_tolerance=brep_fit.DEFAULT_ANGLE,
           progress=None):
    """:func:`.brep_fit.build_shape_within` (``depth`` the upper bound) with clear messages for
    cages OCCT cannot sew (tiny, flat or degenerate) instead of its internals; ``progress`` as
    :func:`.brep.build_shape` takes it (may raise ``Cancelled``)."""
    if not (np.isfinite(tolerance) and tolerance >= 0):
        raise CageError(f"Tolerance must be a distance >= 0 (0: 1e-4 of the cage size), got "
                        f"{tolerance}")
    if not (np.isfinite(angular_tolerance) and angular_tolerance > 0):
        raise CageError(f"AngularTolerance must be > 0 degrees, got {angular_tolerance}")
    size = cage.bounding_size()
    if not size > MIN_CAGE_SIZE:
        raise CageError(f"the cage is too small for a B-rep (size {size:.3g}; OCCT works to "
                        f"1e-7 model units): scale it up to at least {MIN_CAGE_SIZE:g}")
    p = cage.points
    if np.linalg.matrix_rank(p - p.mean(axis=0), tol=1e-12 * size) < 2:
        raise CageError("the cage is degenerate (all points on a line): no surface to make")
    try:
        shape, info = brep_fit.build_shape_within(cage, scheme, tolerance=tolerance,
                                                  angular_tolerance=angular_tolerance,
                                                  max_depth=depth, solid=solid,
                                                  progress=progress)
    except CageError as exc:
        text = str(exc)
        if text.startswith("B-rep:"):
            raise CageError("B-rep failed: the limit surface could not be sewn into a valid "
                            "shell; the cage may be degenerate (coincident points, zero-area "
                            f"or folded faces) or too large/small for OCCT (size {size:.3g})"
                            ) from None
        raise
    if not np.isfinite([info.get("max_gap", 0.0), info.get("max_angle", 0.0)]).all():
        raise CageError("B-rep failed: non-finite patch data (extreme coordinates?)")
    return shape, info


def convert_points(points, placement):
    """Local points of a feature expressed in document coordinates."""
    m = placement.toMatrix()
    r = np.array([[m.A11, m.A12, m.A13], [m.A21, m.A22, m.A23], [m.A31, m.A32, m.A33]])
    return np.asarray(points, dtype=float) @ r.T + np.array([m.A14, m.A24, m.A34])


def is_subdiv_shape(obj):
    return getattr(getattr(obj, "Proxy", None), "Type", None) == TYPE
