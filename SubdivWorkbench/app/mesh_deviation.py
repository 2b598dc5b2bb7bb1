"""Meshes that follow a chord deviation instead of a uniform level (App layer).

The B-rep of a :class:`.shape.SubdivShape` (or any Part shape) is meshed by OCCT
(``MeshPart.meshFromShape`` with ``LinearDeflection`` and ``AngularDeflection``, absolute): flat
regions get few triangles, curved ones many, and no triangle's chord leaves the surface by more
than the deviation. :func:`chord_deviation` measures a mesh against a shape with OCCT's distance.

>>> import SubdivWorkbench as sw
>>> shp = sw.make_subdiv_shape(surface=surf)
>>> m = sw.mesh_by_deviation(shp, deviation=0.01)          # a Mesh.Mesh
>>> feat = sw.deviation_mesh_feature(shp, deviation=0.01)  # a Mesh::Feature in the document
>>> sw.export_mesh_by_deviation(shp, "part.stl", deviation=0.01)
"""

import numpy as np

import FreeCAD

from ..core import CageError

#: default deviation relative to the shape's bounding-box diagonal, and default angular
#: deflection (radians; FreeCAD's own default for meshing shapes)
DEFAULT_RELATIVE = 1e-4
DEFAULT_ANGULAR = 0.5


def _shape(obj):
    shape = obj.Shape if hasattr(obj, "Shape") and not hasattr(obj, "ShapeType") else obj
    if shape is None or shape.isNull() or not shape.Faces:
        raise CageError(f"{getattr(obj, 'Label', 'shape')}: no faces to mesh")
    return shape


def default_deviation(shape):
    return DEFAULT_RELATIVE * shape.BoundBox.DiagonalLength


def mesh_by_deviation(obj, deviation=None, angular=None):
    """``Mesh.Mesh`` of the faces of ``obj`` (a SubdivShape, a Part feature or a shape) whose
    chords stay within ``deviation`` (document units; default 1e-4 of the bounding-box diagonal)
    and whose neighbouring triangles turn by at most ``angular`` radians (default 0.5)."""
    import MeshPart
    shape = _shape(obj)
    dev = default_deviation(shape) if deviation is None else float(deviation)
    ang = DEFAULT_ANGULAR if angular is None else float(angular)
    if not dev > 0 or not ang > 0:
        raise CageError(f"mesh deviation and angle must be > 0 (got {dev}, {ang})")
    shape = shape.copy()
    shape.Placement = FreeCAD.Placement()   # the Mesh::Feature gets the placement, not the points
    return MeshPart.meshFromShape(Shape=shape, LinearDeflection=dev, AngularDeflection=ang,
                                  Relative=False)


def deviation_mesh_feature(obj, deviation=None, angular=None, name=None, doc=None):
    """A ``Mesh::Feature`` with :func:`mesh_by_deviation` of ``obj`` (a copy, no link back)."""
    mesh = mesh_by_deviation(obj, deviation, angular)
    doc = doc or getattr(obj, "Document", None) or FreeCAD.ActiveDocument or FreeCAD.newDocument()
    out = doc.addObject("Mesh::Feature", name or f"{getattr(obj, 'Name', 'Shape')}_Mesh")
    out.Mesh = mesh
    if hasattr(obj, "Placement") and hasattr(obj, "Document"):
        out.Placement = obj.Placement
    out.Label = f"{getattr(obj, 'Label', 'Shape')} (mesh, deviation)"
    doc.recompute()
    return out


MESH_FORMATS = ("stl", "obj", "ply", "off")


def export_mesh_by_deviation(obj, path, deviation=None, angular=None):
    """Write :func:`mesh_by_deviation` of ``obj`` to ``path`` (.stl, .obj, .ply, .off)."""
    ext = str(path).rsplit(".", 1)[-1].lower()
    if ext not in MESH_FORMATS:
        raise ValueError(f"export to .{ext} is not supported; use one of {MESH_FORMATS}")
    mesh = mesh_by_deviation(obj, deviation, angular)
    if hasattr(obj, "Placement") and hasattr(obj, "Document"):
        mesh.Placement = obj.Placement
    mesh.write(str(path))
    return str(path)


def mesh_arrays(mesh):
    """``(points (n, 3), triangles (t, 3))`` of a ``Mesh.Mesh``."""
    pts, tris = mesh.Topology
    return (np.array([tuple(p) for p in pts], dtype=float).reshape(-1, 3),
            np.array(tris, dtype=np.int64).reshape(-1, 3))


def chord_deviation(points, triangles, shape, samples=2000, seed=0):
    """Largest distance to ``shape`` (OCCT ``distToShape``) of points inside the triangles: the
    centroid and the three edge midpoints of ``samples`` triangles picked at random (all when
    fewer), where a chord leaves the surface most. Returns ``(max distance, points measured)``."""
    import Part
    p = np.asarray(points, dtype=float)
    t = np.asarray(triangles)
    rng = np.random.default_rng(seed)
    pick = t if len(t) <= samples else t[rng.choice(len(t), samples, replace=False)]
    a, b, c = p[pick[:, 0]], p[pick[:, 1]], p[pick[:, 2]]
    q = np.concatenate([(a + b + c) / 3, (a + b) / 2, (b + c) / 2, (c + a) / 2])
    worst = 0.0
    for x in q.tolist():
        worst = max(worst, shape.distToShape(Part.Vertex(FreeCAD.Vector(*x)))[0])
    return worst, len(q)
