"""The macro API: make-functions and edits of subdivision features (no GUI imports).

>>> import SubdivWorkbench as sw
>>> box = doc.addObject("Part::Box", "Box")
>>> surf = sw.make_subdiv_surface(source=box, levels=3)
>>> sw.set_sharpness(surf, [(0, 1)], float("inf"))
"""

import numpy as np

import FreeCAD

from ..core import CageError
from . import convert, edgedata, primitives, viewing
from .surface import SubdivSurface, is_subdiv_surface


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
    points, faces = primitives.make(kind, **params)
    return make_subdiv_surface(points=points, faces=faces, scheme=scheme, levels=levels, doc=doc,
                               name=f"Subdiv{kind.capitalize()}")


def set_cage(obj, points, faces, recompute=True):
    """Store a cage on ``obj`` (per-edge values on edges that remain keep their values)."""
    _require(obj)
    convert.store_cage(obj, points, faces)
    _recompute(obj, recompute)
    return obj


def set_cage_points(obj, points, recompute=True):
    """Move the cage points (same topology: the cached stencils are reused)."""
    _require(obj)
    pts = np.asarray(points, dtype=float)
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
    obj.KnotSpacings = edgedata.set_values(obj.KnotSpacings, edges, value,
                                           True if directed else "both")
    _recompute(obj, recompute)
    return obj


def set_sharpness(obj, edges, value, recompute=True):
    """Crease sharpness ``value`` (>= 0, ``float("inf")`` sharp; None = smooth) on cage ``edges``."""
    _require(obj)
    _check_value(value)
    obj.Sharpness = edgedata.set_values(obj.Sharpness, edges, value, False)
    _recompute(obj, recompute)
    return obj


def set_corner_sharpness(obj, vertices, value, recompute=True):
    """Corner sharpness ``value`` (>= 0, ``float("inf")`` sharp; None = smooth) at cage
    ``vertices`` (vertex numbers of the stored cage, or ``"i"`` keys)."""
    _require(obj)
    _check_value(value)
    obj.CornerSharpness = edgedata.set_vertex_values(obj.CornerSharpness, vertices, value)
    _recompute(obj, recompute)
    return obj


def set_holes(obj, faces, hole=True, recompute=True):
    """Mark cage ``faces`` (face numbers) as holes (``hole=False``: shown again). Holes stay in
    the topology (their neighbours are unchanged) but are left out of the Mesh."""
    _require(obj)
    ids = set()
    for f in ([faces] if isinstance(faces, int) else faces):
        if isinstance(f, bool) or not isinstance(f, (int, np.integer)) or f < 0:
            raise CageError(f"face {f!r} is not a face number (int >= 0)")
        ids.add(int(f))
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
    """Write ``obj``'s Mesh to ``path`` (.stl, .obj or .ply, chosen by the extension)."""
    ext = str(path).rsplit(".", 1)[-1].lower()
    if ext not in EXPORT_FORMATS:
        raise ValueError(f"export to .{ext} is not supported; use one of {EXPORT_FORMATS}")
    obj.Mesh.write(str(path))
    return path


def _check_value(value):
    if value is not None and not (isinstance(value, (int, float)) and value >= 0):
        raise CageError(f"edge value must be a number >= 0 or None, got {value!r}")


def _require(obj):
    if not is_subdiv_surface(obj):
        raise TypeError(f"{getattr(obj, 'Label', obj)!r} is not a SubdivSurface")


def _recompute(obj, recompute):
    if recompute:
        obj.Document.recompute()


from .shape_api import continuity_report, export_shape, make_subdiv_shape  # noqa: E402,F401
