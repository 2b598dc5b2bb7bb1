"""Between FreeCAD objects and cages: Part shapes and Mesh features in, ``Mesh.Mesh`` out.

In:  :func:`cage_data_from_shape` (planar polygon faces of a Part shape: Part::Box, PartDesign
     bodies, Draft objects), :func:`cage_data_from_mesh` (a Mesh), both welding coincident points
     within a tolerance and returning ``(points (n, 3) float, faces list of tuples)``;
     :func:`cage_data_from_object` picks one for a document object.
Out: :func:`mesh_from_arrays` hands ``(points, triangles)`` to FreeCAD. Everything is validated in
     numpy first: ``Mesh.Mesh`` segfaults on out-of-range indices.

Routes for the hand-over (``benchmarks/bench_handover.py`` measures them): ``"bms"`` writes
FreeCAD's own binary mesh format with numpy (points, facets and facet neighbours, no merging, no
reordering) and reads it back, ``"stl"`` writes binary STL (FreeCAD merges and reorders points),
``"lists"`` passes Python lists of ``Vector`` and index tuples. ``"bms"`` is the default; if the
counts read back differ from the arrays (another FreeCAD version), the list route is used.
"""

import os
import struct
import tempfile

import numpy as np

from ..core import Cage, CageError
from ..core._jit import njit

ROUTES = ("bms", "stl", "lists")
DEFAULT_ROUTE = "bms"
_BMS_MAGIC = struct.pack("<II", 0xA0B0C0D0, 0x010000)
_OPEN = np.uint32(0xFFFFFFFF)


# ---- validation ---------------------------------------------------------------------------------
def check_mesh_arrays(points, triangles):
    """``(points (n, 3) float32, triangles (t, 3) uint32)`` that are safe to give ``Mesh.Mesh``.

    Raises :class:`CageError` on a wrong shape, NaN or infinite coordinates, or indices out of range.
    """
    pts = _check_points(points)
    return pts, _check_triangles(triangles, len(pts))


def _check_triangles(triangles, n_points):
    """(t, 3) uint32 triangles, or :class:`CageError` (shape, type, indices out of range)."""
    tri = np.asarray(triangles)
    if tri.size == 0:
        tri = tri.reshape(0, 3)
    if tri.ndim != 2 or tri.shape[1] != 3:
        raise CageError(f"mesh triangles must be a (t, 3) array, got shape {tri.shape}")
    if tri.size and not np.issubdtype(tri.dtype, np.integer):
        raise CageError(f"mesh triangles must be integers, got {tri.dtype}")
    if tri.size:
        out = np.flatnonzero(((tri < 0) | (tri >= n_points)).any(axis=1))
        if len(out):
            raise CageError(f"mesh triangles with indices out of range 0..{n_points - 1}: "
                            f"{out[:8].tolist()}", out)
    return np.ascontiguousarray(tri, dtype=np.uint32)


def _check_points(points):
    """(n, 3) float32 points, or :class:`CageError` (shape, NaN or infinite, too large)."""
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise CageError(f"mesh points must be an (n, 3) array, got shape {pts.shape}")
    bad = np.flatnonzero(~np.isfinite(pts).all(axis=1))
    if len(bad):
        raise CageError(f"NaN or infinite mesh points: {bad[:8].tolist()}", bad)
    f32 = pts.astype(np.float32)
    if not np.isfinite(f32).all():
        raise CageError("mesh points too large for single precision")
    return np.ascontiguousarray(f32)


def triangle_neighbours(triangles, n_points=None):
    """(t, 3) uint32: the triangle across edge ``(p[i], p[i+1])`` of each triangle, or 0xFFFFFFFF.

    FreeCAD's facet neighbour convention. Where an edge is used twice in the same direction (a
    badly oriented soup) the match is arbitrary but still in range.
    """
    tri = np.asarray(triangles, dtype=np.int64)
    t = len(tri)
    if t == 0:
        return np.zeros((0, 3), dtype=np.uint32)
    n = int(tri.max()) + 1 if n_points is None else max(int(n_points), 1)
    a = tri.ravel()
    b = tri[:, [1, 2, 0]].ravel()
    directed = a * n + b
    order = np.argsort(directed)
    sd = directed[order]
    reverse = b * n + a
    pos = np.minimum(np.searchsorted(sd, reverse), len(sd) - 1)
    hit = sd[pos] == reverse
    nb = np.where(hit, order[pos] // 3, -1)
    return np.where(nb < 0, _OPEN, nb).astype(np.uint32).reshape(t, 3)


def fan_neighbours(topology):
    """Triangle neighbours of :meth:`Topology.triangles` (fan triangulation) by index arithmetic.

    Equal to :func:`triangle_neighbours` of the same triangles, without sorting: face half-edge
    ``k`` of an n-gon lies in fan triangle ``max(0, min(k - 1, n - 3))``, and its neighbour is the
    triangle holding the twin half-edge; the diagonals join consecutive triangles of one fan.
    """
    fo = np.asarray(topology.face_offsets)
    n_tri = int(fo[-1]) - 2 * (len(fo) - 1)
    out = np.empty((n_tri, 3), dtype=np.uint32)
    _fan_neighbours(fo, np.asarray(topology.he_twin), np.empty(int(fo[-1]), dtype=np.int64), out)
    return out


@njit
def _fan_neighbours(fo, twin, he_tri, out):
    t = 0
    for f in range(len(fo) - 1):              # the fan triangle of every face half-edge
        a, n = fo[f], fo[f + 1] - fo[f]
        for k in range(n):
            he_tri[a + k] = t + min(max(k - 1, 0), n - 3)
        t += n - 2
    t = 0
    for f in range(len(fo) - 1):
        a, n = fo[f], fo[f + 1] - fo[f]
        for k in range(n):
            slot = 0 if k == 0 else (2 if k == n - 1 else 1)
            tw = twin[a + k]
            out[he_tri[a + k], slot] = he_tri[tw] if tw >= 0 else 0xFFFFFFFF
        for j in range(t, t + n - 2):          # diagonals join consecutive triangles of a fan
            if j + 1 < t + n - 2:
                out[j, 2] = j + 1
            if j > t:
                out[j, 0] = j - 1
        t += n - 2


def drop_faces(topology, triangles, neighbours, keep):
    """``(triangles, neighbours)`` of the fan triangles of the faces where ``keep`` is True.

    ``triangles`` / ``neighbours`` are :meth:`Topology.triangles` and :func:`fan_neighbours` of
    ``topology`` (``n_faces - 2`` triangles per face, face after face). Dropped facets are removed,
    the others renumbered; a neighbour that was dropped becomes 0xFFFFFFFF (no neighbour). Points
    are not touched (their count stays the core's).
    """
    keep = np.asarray(keep, dtype=bool)
    sizes = np.diff(np.asarray(topology.face_offsets, dtype=np.int64))
    if keep.shape != sizes.shape:
        raise CageError(f"face mask has {keep.size} entries for {sizes.size} faces")
    if keep.all():
        return triangles, neighbours
    kept = np.repeat(keep, sizes - 2)
    renumber = np.full(len(kept) + 1, -1, dtype=np.int64)        # last entry: "no neighbour"
    renumber[np.flatnonzero(kept)] = np.arange(int(kept.sum()), dtype=np.int64)
    nb = np.asarray(neighbours, dtype=np.int64)[kept]
    nb = renumber[np.where(nb == int(_OPEN), len(kept), nb)]
    return (np.ascontiguousarray(np.asarray(triangles)[kept]),
            np.where(nb < 0, _OPEN, nb).astype(np.uint32))


# ---- Mesh hand-over -------------------------------------------------------------------------------
def mesh_from_arrays(points, triangles, route=None, neighbours=None):
    """A ``Mesh.Mesh`` with exactly these points and triangles (validated first).

    ``route``: one of :data:`ROUTES` (default :data:`DEFAULT_ROUTE`); ``neighbours``: (t, 3) facet
    neighbours for ``"bms"`` when known (e.g. :func:`fan_neighbours`), else computed.
    """
    route = route or DEFAULT_ROUTE
    if route not in ROUTES:
        raise ValueError(f"unknown mesh route {route!r}; use one of {ROUTES}")
    pts, tri = check_mesh_arrays(points, triangles)
    if route == "lists":
        return _mesh_via_lists(pts, tri)
    if route == "stl":
        return _mesh_via_stl(pts, tri)
    return MeshHandover(tri, neighbours, len(pts)).mesh(pts)


class MeshHandover:
    """Triangles and facet neighbours of one output topology, checked and packed once into the
    facet block of FreeCAD's binary mesh format (:func:`write_bms`), so a cage-point edit only
    converts and writes the points: :meth:`mesh` gives the ``Mesh.Mesh`` for new points.

    ``neighbours``: (t, 3) facet neighbours (e.g. :func:`fan_neighbours`), computed when None.
    """

    def __init__(self, triangles, neighbours, n_points):
        tri = _check_triangles(triangles, n_points)
        if neighbours is None:
            neighbours = triangle_neighbours(tri, n_points)
        else:
            neighbours = np.asarray(neighbours)
            if neighbours.shape != tri.shape:
                raise CageError(f"neighbours shape {neighbours.shape} != triangles {tri.shape}")
            neighbours = np.ascontiguousarray(neighbours, dtype=np.uint32)
            bad = (neighbours != _OPEN) & (neighbours >= len(tri))
            if bad.any():
                raise CageError("facet neighbours out of range")
        self.n_points = int(n_points)
        self.triangles = tri
        self.neighbours = neighbours
        self.facets = bms_facets(tri, neighbours)

    def mesh(self, points):
        """The ``Mesh.Mesh`` of these points (checked: shape, finite, single precision)."""
        pts = _check_points(points)
        if len(pts) != self.n_points:
            raise CageError(f"{len(pts)} mesh points for a topology of {self.n_points}")
        mesh = _read_temp(".bms", lambda path: write_bms(path, pts, self.triangles, None,
                                                         facets=self.facets))
        if mesh.CountPoints != len(pts) or mesh.CountFacets != len(self.triangles):
            mesh = _mesh_via_lists(pts, self.triangles)     # another BMS layout
        return mesh


def _mesh_via_lists(pts, tri):
    import FreeCAD
    import Mesh
    vec = FreeCAD.Vector
    return Mesh.Mesh(([vec(*p) for p in pts.tolist()], [tuple(f) for f in tri.tolist()]))


def bms_facets(tri, neighbours):
    """The facet block of a BMS file (corners and neighbours), for :func:`write_bms`."""
    facets = np.empty((len(tri), 6), dtype="<u4")
    facets[:, :3] = tri
    facets[:, 3:] = neighbours
    return facets.tobytes()


def write_bms(path, pts, tri, neighbours, facets=None):
    """FreeCAD's binary mesh file (``MeshKernel::Write``): header, points, facets, bounding box.
    ``facets``: the facet block from :func:`bms_facets` when already made (a live drag)."""
    with open(path, "wb") as f:
        f.write(_BMS_MAGIC)
        f.write(b"SubdivWorkbench".ljust(256, b" "))
        f.write(struct.pack("<II", len(pts), len(tri)))
        f.write(pts.astype("<f4", copy=False).tobytes())
        f.write(facets if facets is not None else bms_facets(tri, neighbours))
        if len(pts):
            lo, hi = pts.min(axis=0), pts.max(axis=0)
        else:
            lo = hi = np.zeros(3, dtype=np.float32)
        f.write(np.array([lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]], dtype="<f4").tobytes())


def _read_temp(suffix, writer):
    import Mesh
    fd, path = tempfile.mkstemp(suffix=suffix, prefix="subdiv-")
    os.close(fd)
    try:
        writer(path)
        return Mesh.Mesh(path)
    finally:
        os.unlink(path)


def write_binary_stl(path, pts, tri):
    """Binary STL of these triangles (facet normals from the corner points)."""
    rec = np.zeros(len(tri), dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
    v = pts[tri]
    rec["v"] = v
    n = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    length = np.linalg.norm(n, axis=1, keepdims=True)
    rec["n"] = n / np.where(length > 0, length, 1)
    with open(path, "wb") as f:
        f.write(b"SubdivWorkbench".ljust(80, b" "))
        f.write(struct.pack("<I", len(tri)))
        f.write(rec.tobytes())


def _mesh_via_stl(pts, tri):
    return _read_temp(".stl", lambda path: write_binary_stl(path, pts, tri))


def mesh_arrays(mesh):
    """``(points (n, 3) float, triangles (t, 3) int)`` of a ``Mesh.Mesh`` (placement applied)."""
    points, facets = mesh.Topology
    pts = np.array([(p.x, p.y, p.z) for p in points], dtype=float).reshape(-1, 3)
    tri = np.array(facets, dtype=np.int64).reshape(-1, 3)
    return pts, tri


def cage_to_mesh(cage, route=None):
    """The cage's polygons as a Mesh (fan triangles, no added points)."""
    return mesh_from_arrays(cage.points, cage.triangles(), route=route,
                            neighbours=fan_neighbours(cage.topology))


# ---- cages from FreeCAD objects -------------------------------------------------------------------
def weld(points, tolerance):
    """``(unique points, index map)``: points closer than ``tolerance`` become one (first kept).

    Unique points are numbered in order of first occurrence, so the same input order always gives
    the same numbering (per-edge data keyed by vertex pairs stays put).
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    n = len(pts)
    if n == 0:
        return pts, np.zeros(0, dtype=np.int64)
    pairs = cKDTree(pts).query_pairs(float(tolerance), output_type="ndarray")
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, label = connected_components(graph, directed=False)
    first = np.full(label.max() + 1, n, dtype=np.int64)
    np.minimum.at(first, label, np.arange(n))
    rank = np.empty(len(first), dtype=np.int64)
    rank[np.argsort(first)] = np.arange(len(first))
    index = rank[label]
    return pts[np.sort(first)], index


def _faces_after_weld(corner_faces, index):
    """Faces as index tuples after welding; consecutive repeats removed, short faces reported."""
    faces, short = [], []
    for fi, corners in enumerate(corner_faces):
        ids = [int(index[c]) for c in corners]
        out = [v for k, v in enumerate(ids) if v != ids[k - 1]] if len(ids) > 1 else ids
        if len(out) < 3:
            short.append(fi)
        faces.append(tuple(out))
    if short:
        raise CageError(f"faces that collapse to fewer than 3 points after welding: {short[:8]}",
                        short)
    return faces


def default_tolerance(points):
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    if len(pts) == 0:
        return 1e-9
    return max(1e-9, 1e-7 * float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0))))


def cage_data_from_shape(shape, tolerance=None):
    """``(points, faces)`` of a Part shape whose faces are planar polygons.

    Each face's outer wire gives one polygon, ordered counter-clockwise seen from the face's
    outward normal (face orientation respected). Raises :class:`CageError` naming the faces that
    have curved edges, holes or are not planar.

    Numbering (what per-edge and per-vertex values are keyed by) does not depend on the FreeCAD
    version: cage points follow the shape's own ``shape.Vertexes`` order (the order FreeCAD
    stores; vertices closer than the tolerance become the first of them, vertices on no face
    are left out), faces follow ``shape.Faces`` and each polygon starts at its lowest point
    number. (``OuterWire.OrderedVertexes`` starts at another corner on 1.0 than on 0.20.2.)
    """
    faces = list(shape.Faces)
    if not faces:
        raise CageError("the shape has no faces (a cage needs planar polygon faces)")
    corners, corner_faces, curved, holes, nonplanar = [], [], [], [], []
    curved_faces = []
    for i, face in enumerate(faces):
        if any(not _is_line(e) for e in face.Edges):
            # a sphere, a cylinder's side: no polygon at all; a plane with arcs: curved edges
            (curved if _is_plane(face) else curved_faces).append(i)
            continue
        if len(face.Wires) != 1:
            holes.append(i)
            continue
        poly = np.array([tuple(v.Point) for v in face.OuterWire.OrderedVertexes], dtype=float)
        if len(poly) < 3:
            curved.append(i)
            continue
        normal = _newell(poly)
        u0, u1, v0, v1 = face.ParameterRange
        ref = np.array(tuple(face.normalAt(0.5 * (u0 + u1), 0.5 * (v0 + v1))))
        if np.dot(normal, ref) < 0:
            poly = poly[::-1]
            normal = -normal
        size = np.linalg.norm(poly.max(axis=0) - poly.min(axis=0))
        length = np.linalg.norm(normal)
        if length == 0 or np.abs((poly - poly.mean(axis=0)) @ (normal / length)).max() \
                > 1e-6 * max(size, 1e-12):
            nonplanar.append(i)
            continue
        corner_faces.append(range(len(corners), len(corners) + len(poly)))
        corners.extend(poly.tolist())
    problems = []
    if curved_faces:
        problems.append(f"curved faces cannot be a cage (a cage needs planar polygon faces): "
                        f"{_names(curved_faces)}")
    if curved:
        problems.append(f"faces with curved edges: {_names(curved)}")
    if holes:
        problems.append(f"faces with holes: {_names(holes)}")
    if nonplanar:
        problems.append(f"faces that are not planar: {_names(nonplanar)}")
    if problems:
        raise CageError("the shape is not a polygon cage; " + "; ".join(problems),
                        curved_faces + curved + holes + nonplanar)
    tol = default_tolerance(corners) if tolerance is None else float(tolerance)
    vertexes = np.array([tuple(v.Point) for v in shape.Vertexes], dtype=float).reshape(-1, 3)
    offset = len(vertexes)
    points, index = weld(np.concatenate([vertexes, np.asarray(corners, dtype=float)
                                         .reshape(-1, 3)]), tol)
    faces = _faces_after_weld([range(r.start + offset, r.stop + offset) for r in corner_faces],
                              index)
    return _start_at_lowest(*_drop_unused(points, faces))


def _drop_unused(points, faces):
    """Points no face uses removed, the others renumbered in order."""
    used = np.zeros(len(points), dtype=bool)
    used[[v for f in faces for v in f]] = True
    if used.all():
        return points, faces
    new = np.cumsum(used) - 1
    return points[used], [tuple(int(new[v]) for v in f) for f in faces]


def _start_at_lowest(points, faces):
    """Each face rotated (order kept) to start at its lowest point number."""
    out = []
    for f in faces:
        k = f.index(min(f))
        out.append(tuple(f[k:]) + tuple(f[:k]))
    return points, out


def _is_plane(face):
    try:
        surface = face.Surface
    except Exception:               # a surface type Part has no Python class for
        return False
    import Part
    return isinstance(surface, Part.Plane)


def _is_line(edge):
    import Part
    try:
        return isinstance(edge.Curve, (Part.Line, Part.LineSegment))
    except Exception:               # "undefined curve type": a degenerate (seam) edge
        return False


def _names(ids):
    text = ", ".join(f"Face{i + 1}" for i in ids[:8])
    return text + (f" ... ({len(ids) - 8} more)" if len(ids) > 8 else "")


def _newell(poly):
    """Area-weighted normal of a polygon (Newell's method)."""
    nxt = np.roll(poly, -1, axis=0)
    return 0.5 * np.cross(poly, nxt).sum(axis=0)


def cage_data_from_mesh(mesh, tolerance=None):
    """``(points, faces)`` of a ``Mesh.Mesh`` (triangles), coincident points welded."""
    pts, tri = mesh_arrays(mesh)
    if len(tri) == 0:
        raise CageError("the mesh has no facets")
    tol = default_tolerance(pts) if tolerance is None else float(tolerance)
    points, index = weld(pts, tol)
    return points, _faces_after_weld(tri.tolist(), index)


def source_kind(obj):
    """What :func:`cage_data_from_object` reads from ``obj``: ``"surface"`` (a SubdivSurface's
    output), ``"mesh"``, ``"shape"`` (a Part shape) or None."""
    proxy = getattr(obj, "Proxy", None)
    if proxy is not None and hasattr(proxy, "output_cage"):
        return "surface"
    if obj.isDerivedFrom("Mesh::Feature"):
        return "mesh"
    shape = getattr(obj, "Shape", None)
    if shape is not None and not shape.isNull():
        return "shape"
    return None


def cage_data_from_object(obj, tolerance=None):
    """``(points, faces)`` of a document object: a SubdivSurface (its output), a Mesh feature or
    a Part shape (Part::Box, PartDesign body, Draft object, ...), in global coordinates."""
    proxy = getattr(obj, "Proxy", None)
    if proxy is not None and hasattr(proxy, "output_cage"):
        out = proxy.output_cage(obj)
        return out.points @ _rotation(obj.Placement).T + _translation(obj.Placement), out.faces
    if obj.isDerivedFrom("Mesh::Feature"):
        return cage_data_from_mesh(obj.Mesh, tolerance)
    shape = getattr(obj, "Shape", None)
    if shape is not None and not shape.isNull():
        return cage_data_from_shape(shape, tolerance)
    raise CageError(f"{obj.Label} has no faces to use as a cage (need a shape or a mesh)")


def _matrix(placement):
    m = placement.toMatrix()
    return np.array([[m.A11, m.A12, m.A13, m.A14], [m.A21, m.A22, m.A23, m.A24],
                     [m.A31, m.A32, m.A33, m.A34]], dtype=float)


def _rotation(placement):
    return _matrix(placement)[:, :3]


def _translation(placement):
    return _matrix(placement)[:, 3]


def to_local(points, placement):
    """Global points expressed in the frame of ``placement``."""
    r, t = _rotation(placement), _translation(placement)
    return (np.asarray(points, dtype=float) - t) @ np.linalg.inv(r).T


def make_cage(points, faces, **options):
    """A core :class:`Cage` (validated) from ``points`` and ``faces``."""
    return Cage(points, faces, **options)


def store_cage(obj, points, faces):
    """Write a cage into the ``CagePoints`` / ``CageFaceSizes`` / ``CageFaceIndices`` properties
    of a feature (checked: finite (n, 3) points, integer faces)."""
    import FreeCAD
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 3 or not np.isfinite(pts).all():
        raise CageError(f"cage points must be a finite (n, 3) array, got shape {pts.shape}")
    faces = [tuple(int(v) for v in f) for f in faces]
    obj.CagePoints = [FreeCAD.Vector(*p) for p in pts.tolist()]
    obj.CageFaceSizes = [len(f) for f in faces]
    obj.CageFaceIndices = [v for f in faces for v in f]
    return faces
