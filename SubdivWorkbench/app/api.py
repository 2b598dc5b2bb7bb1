"""The macro API: make-functions and edits of subdivision features (no GUI imports).

>>> import SubdivWorkbench as sw
>>> box = doc.addObject("Part::Box", "Box")
>>> surf = sw.make_subdiv_surface(source=box, levels=3)
>>> sw.set_sharpness(surf, [(0, 1)], float("inf"))
"""

import numpy as np

import FreeCAD

from ..core import BOUNDARY_MODES, CageError, available_schemes
from ..core.schemes.base import check_levels
from . import convert, edgedata, primitives, viewing
from .surface import SubdivSurface, is_subdiv_surface, max_levels


def _document(doc):
    doc = doc or FreeCAD.ActiveDocument
    if doc is None:
        doc = FreeCAD.newDocument()
    return doc


def make_subdiv_surface(source=None, points=None, faces=None, scheme="catmull-clark", levels=3,
                        doc=None, *, limit=True, boundary="edge-only", name="SubdivSurface",
                        recompute=True):
    """A new SubdivSurface feature.

    source : a document object (Part shape with planar polygon faces, Mesh feature or another
        SubdivSurface), or None to use ``points`` and ``faces`` (a stored cage).
    points : (n, 3) float; faces : sequence of index sequences (counter-clockwise from outside).
    Returns the object; with ``recompute`` the document is recomputed (check ``obj.isValid()``
    and ``obj.Status``).
    """
    if source is None and (points is None or faces is None):
        raise CageError("make_subdiv_surface needs a source object, or points and faces")
    # everything is checked before an object is added: a refusal leaves the document as it was
    scheme = check_scheme(scheme, available_schemes())
    levels = check_levels(levels, max_levels(), "levels")
    boundary = check_choice(boundary, BOUNDARY_MODES, "boundary")
    if not isinstance(limit, (bool, np.bool_, int)):
        raise CageError(f"limit must be True or False, got {limit!r}")
    if source is not None and not hasattr(source, "TypeId"):
        raise CageError(f"source must be a document object, got {type(source).__name__}")
    if source is None:
        import warnings
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            convert.make_cage(points, faces)          # a bad cage fails here, named
    doc = _document(doc)
    obj = doc.addObject("Mesh::FeaturePython", name)
    SubdivSurface(obj)
    obj.Scheme = scheme
    obj.Levels = int(levels)
    obj.Limit = bool(limit)
    obj.BoundaryMode = boundary
    if source is not None:
        obj.Source = source
    else:
        set_cage(obj, points, faces, recompute=False)
    viewing.attach(obj, "SubdivSurface")
    viewing.hide_source_after_success(obj.Proxy, source)   # a failed surface leaves it shown
    if recompute:
        doc.recompute()
    return obj


def make_cage_primitive(kind, doc=None, scheme="catmull-clark", levels=3, **params):
    """A SubdivSurface on a stored cage primitive: ``kind`` in ``"cube", "cylinder", "torus",
    "plane"`` with that primitive's parameters (see :mod:`.primitives`, e.g. ``sides``, ``rings``,
    ``nx``, ``ny``, ``divisions``)."""
    points, faces = _primitive(kind, params)
    return make_subdiv_surface(points=points, faces=faces, scheme=scheme, levels=levels, doc=doc,
                               name=f"Subdiv{kind.capitalize()}")


def check_scheme(scheme, schemes):
    """``scheme`` spelled as the registry spells it (``"Catmull_Clark"`` -> ``"catmull-clark"``);
    :class:`CageError` naming the choices for anything else."""
    if not isinstance(scheme, str):
        raise CageError(f"scheme must be a name, got {scheme!r}; use one of {', '.join(schemes)}")
    key = scheme.strip().lower().replace("_", "-").replace(" ", "-")
    if key not in schemes:
        raise CageError(f"unknown scheme {scheme!r}; use one of {', '.join(schemes)}")
    return key


def check_choice(value, choices, what):
    if not isinstance(value, str) or value not in choices:
        raise CageError(f"unknown {what} {value!r}; use one of {', '.join(choices)}")
    return value


#: whole-number primitive parameters and their largest values (a cube of 1000 divisions
#: already has 6 M faces); every other parameter is a size or a flag
PRIMITIVE_COUNTS = {"divisions": 1000, "sides": 10_000, "segments": 10_000, "rings": 10_000,
                    "nx": 3000, "ny": 3000}
PRIMITIVE_FLAGS = ("caps",)


def _primitive(kind, params):
    """:func:`primitives.make` with every parameter checked first (:class:`CageError`)."""
    import inspect
    if not isinstance(kind, str) or kind not in primitives.KINDS:
        raise CageError(f"unknown cage primitive {kind!r}; use one of {primitives.KINDS}")
    known = inspect.signature(getattr(primitives, kind)).parameters
    unknown = sorted(set(params) - set(known))
    if unknown:
        raise CageError(f"{kind}: unknown parameters {unknown}; it takes {sorted(known)}")
    checked = {}
    for name, value in params.items():
        if name in PRIMITIVE_COUNTS:
            checked[name] = check_levels(value, PRIMITIVE_COUNTS[name], f"{kind} {name}")
        elif name in PRIMITIVE_FLAGS:
            if not isinstance(value, (bool, np.bool_)):
                raise CageError(f"{kind} {name} must be True or False, got {value!r}")
            checked[name] = bool(value)
        else:
            if isinstance(value, (bool, np.bool_)) or not isinstance(
                    value, (int, float, np.integer, np.floating)) or not np.isfinite(value) \
                    or not value > 0:
                raise CageError(f"{kind} {name} must be a finite number > 0, got {value!r}")
            checked[name] = float(value)
    try:
        return primitives.make(kind, **checked)
    except ValueError as exc:
        raise CageError(str(exc)) from None


def set_cage(obj, points, faces, recompute=True):
    """Store a cage on ``obj`` (per-edge values on edges that remain keep their values).
    The cage is checked first: a refused one leaves the stored cage as it was."""
    _require(obj)
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        convert.make_cage(points, faces)
    convert.store_cage(obj, points, faces)
    _recompute(obj, recompute)
    return obj


def set_cage_points(obj, points, recompute=True):
    """Move the cage points (same topology: the cached stencils are reused)."""
    _require(obj)
    from ..core.cage import _points_array
    pts = _points_array(points)
    if pts.shape != (len(obj.CagePoints), 3) or not np.isfinite(pts).all():
        raise CageError(f"expected {len(obj.CagePoints)} finite points, got shape {pts.shape}")
    obj.CagePoints = [FreeCAD.Vector(*p) for p in pts.tolist()]
    _recompute(obj, recompute)
    return obj


def set_knot_spacing(obj, edges, value, directed=False, recompute=True):
    """Knot spacing ``value`` (>= 0; 0 = crease; None = back to the default) on cage ``edges``
    (vertex pairs (i, j) or ``"i-j"``). ``directed=True`` sets only the interval at ``i`` (the
    quadratic scheme reads each end); otherwise both ends get the value."""
    _require(obj)
    _check_value(value)
    if value is not None and not np.isfinite(value):
        raise CageError(f"a knot spacing must be finite, got {value!r}")
    _require_edges(obj, edges)
    obj.KnotSpacings = edgedata.set_values(obj.KnotSpacings, edges, value,
                                           True if directed else "both")
    _recompute(obj, recompute)
    return obj


def set_sharpness(obj, edges, value, recompute=True):
    """Crease sharpness ``value`` (>= 0, ``float("inf")`` sharp; None = smooth) on cage
    ``edges`` (pairs that are not edges of the current cage are refused)."""
    _require(obj)
    _check_value(value)
    _require_edges(obj, edges)
    obj.Sharpness = edgedata.set_values(obj.Sharpness, edges, value, False)
    _recompute(obj, recompute)
    return obj


def set_corner_sharpness(obj, vertices, value, recompute=True):
    """Corner sharpness ``value`` (>= 0, ``float("inf")`` sharp; None = smooth) at cage
    ``vertices`` (vertex numbers of the stored cage, or ``"i"`` keys)."""
    _require(obj)
    _check_value(value)
    _require_vertices(obj, vertices)
    obj.CornerSharpness = edgedata.set_vertex_values(obj.CornerSharpness, vertices, value)
    _recompute(obj, recompute)
    return obj


def set_holes(obj, faces, hole=True, recompute=True):
    """Mark cage ``faces`` (face numbers) as holes (``hole=False``: shown again). Holes stay in
    the topology (their neighbours are unchanged) but are left out of the Mesh."""
    _require(obj)
    ids = set()
    if isinstance(faces, (str, bytes, float)):
        raise CageError(f"faces must be face numbers, got {faces!r}")
    if isinstance(faces, np.ndarray):
        faces = faces.ravel().tolist() if faces.dtype.kind in "iu" else list(faces.ravel())
    for f in ([faces] if isinstance(faces, (int, np.integer)) else faces):
        if isinstance(f, (bool, np.bool_)) or not isinstance(f, (int, np.integer)) or f < 0:
            raise CageError(f"face {f!r} is not a face number (int >= 0)")
        ids.add(int(f))
    n_faces = len(obj.CageFaceSizes)
    out = sorted(f for f in ids if f >= n_faces)
    if hole and out:
        raise CageError(f"faces {out[:8]} are not faces of the cage (it has {n_faces})")
    current = {int(f) for f in obj.HoleFaces}
    obj.HoleFaces = sorted(current | ids if hole else current - ids)
    _recompute(obj, recompute)
    return obj


def cage_edges(obj):
    """(m, 2) int array: the edges of ``obj``'s current cage (stored vertex numbers)."""
    _require(obj)
    cage = obj.Proxy.cage(obj)
    if cage.point_map is not None and (cage.point_map < 0).any():
        back = np.flatnonzero(cage.point_map >= 0)
        return back[cage.edges]
    return np.array(cage.edges)


def to_mesh_feature(obj, name=None, doc=None):
    """A plain ``Mesh::Feature`` holding a copy of ``obj``'s Mesh (no link back)."""
    doc = doc or obj.Document
    out = doc.addObject("Mesh::Feature", name or f"{obj.Name}_Mesh")
    out.Mesh = obj.Mesh.copy()
    out.Label = f"{obj.Label} (mesh)"
    doc.recompute()
    return out


EXPORT_FORMATS = ("stl", "obj", "ply")


def export_mesh(obj, path):
    """Write ``obj``'s Mesh to ``path`` (.stl, .obj or .ply, chosen by the extension),
    atomically (a temporary file in the same folder renamed over ``path``); a missing folder,
    an empty or non-finite mesh: :class:`CageError`."""
    from ..core.files import atomic_path
    ext = str(path).rsplit(".", 1)[-1].lower()
    if ext not in EXPORT_FORMATS:
        raise ValueError(f"export to .{ext} is not supported; use one of {EXPORT_FORMATS}")
    mesh = obj.Mesh
    if mesh.CountFacets == 0:
        raise CageError(f"{path}: {getattr(obj, 'Label', obj)} has an empty mesh (recompute it)")
    pts, _ = convert.mesh_arrays(mesh)
    if pts.size and not np.isfinite(pts).all():
        raise CageError(f"{path}: not written: the mesh has non-finite points")
    with atomic_path(str(path)) as tmp:
        mesh.write(tmp)
    return path


def _check_value(value):
    if value is not None and (isinstance(value, (bool, np.bool_))
                              or not isinstance(value, (int, float, np.integer, np.floating))
                              or not value >= 0):
        raise CageError(f"edge value must be a number >= 0 or None, got {value!r}")


def _require_edges(obj, edges):
    """Refuse vertex pairs that are not edges of ``obj``'s current cage (before storing)."""
    if isinstance(edges, (str, bytes)):
        edges = [edges]
    pairs = edgedata.edge_pairs(edges)
    if not pairs:
        return
    known = {tuple(e) for e in cage_edges(obj).tolist()}
    bad = [p for p in pairs if (min(p), max(p)) not in known and (max(p), min(p)) not in known]
    if bad:
        raise CageError(f"not edges of the cage of {obj.Label}: {bad[:8]}")


def _require_vertices(obj, vertices):
    ids = edgedata.vertex_ids(vertices)
    n = len(obj.CagePoints)
    bad = [i for i in ids if i >= n]
    if bad:
        raise CageError(f"not vertices of the cage of {obj.Label} (it has {n}): {bad[:8]}")


def _require(obj):
    if not is_subdiv_surface(obj):
        raise TypeError(f"{getattr(obj, 'Label', obj)!r} is not a SubdivSurface")


def _recompute(obj, recompute):
    if recompute:
        obj.Document.recompute()


_SHAPE_API = ("continuity_report", "export_shape", "make_subdiv_shape")


def __getattr__(name):
    """The B-rep functions of :mod:`.shape_api`, imported when first asked for (they load
    FreeCAD's Part module, which a mesh surface's first recompute does not need)."""
    if name in _SHAPE_API:
        from . import shape_api
        return getattr(shape_api, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
