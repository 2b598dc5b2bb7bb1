"""The control cage: points, polygons, per-edge sharpness and knot spacings, validated once."""

import itertools
import math
import warnings

import numpy as np

from .errors import CageError, fail
from .topology import INDEX, Topology

BOUNDARY_MODES = ("edge-only", "edge-and-corner", "none")
CREASE_METHODS = ("uniform", "chaikin")
INFINITE_SHARPNESS = 10.0     # OpenSubdiv: sharpness >= 10 is infinitely sharp


def _faces_to_arrays(faces):
    """Faces as ``(offsets, indices)``; accepts a list of index sequences or such a pair."""
    if isinstance(faces, tuple) and len(faces) == 2 and isinstance(faces[0], np.ndarray) \
            and faces[0].ndim == 1 and isinstance(faces[1], np.ndarray):
        return np.asarray(faces[0], dtype=np.int64), np.asarray(faces[1], dtype=np.int64)
    if isinstance(faces, np.ndarray) and faces.ndim == 2:
        k = faces.shape[1]
        return k * np.arange(len(faces) + 1, dtype=np.int64), faces.astype(np.int64).ravel()
    faces = list(faces)
    try:                      # the common case, done by numpy's and itertools' own loops
        sizes = np.fromiter(map(len, faces), dtype=np.int64, count=len(faces))
        values = np.fromiter(itertools.chain.from_iterable(faces), dtype=float,
                             count=int(sizes.sum()))
        if not (np.isfinite(values) & (values == np.round(values))).all():
            raise ValueError
    except (TypeError, ValueError):
        bad = next(i for i, f in enumerate(faces) if not _is_index_sequence(f))
        raise CageError(f"face {bad} is not a sequence of vertex indices: {faces[bad]!r}",
                        [bad]) from None
    offsets = np.zeros(len(sizes) + 1, dtype=np.int64)
    np.cumsum(sizes, out=offsets[1:])
    return offsets, values.astype(np.int64)


def _is_index_sequence(face):
    try:
        return all(float(v) == int(v) for v in face)
    except (TypeError, ValueError, OverflowError):
        return False


def _pairs_values(mapping, what):
    """``{(i, j): value}`` as an (k, 2) int array and a (k,) float array, values checked."""
    if not mapping:
        return np.zeros((0, 2), dtype=INDEX), np.zeros(0)
    items = list(dict(mapping).items())
    try:
        pairs = np.array([(int(k[0]), int(k[1])) for k, _ in items], dtype=np.int64).reshape(-1, 2)
        values = np.array([float(v) for _, v in items], dtype=float)
    except (TypeError, ValueError, IndexError):
        raise CageError(f"{what} must map vertex pairs (i, j) to numbers") from None
    return pairs, values


class Cage:
    """A polygonal control cage.

    Parameters
    ----------
    points : (n, 3) float
    faces : sequence of index sequences (sizes >= 3, counter-clockwise seen from outside), or an
        (f, k) int array, or ``(offsets, indices)`` arrays.
    sharpness : {(i, j): float}, optional
        Edge sharpness, either order; ``inf`` (or >= 10) is infinitely sharp, fractions semi-sharp.
    corner_sharpness : {i: float}, optional
    knots : {(i, j): float}, optional
        Knot intervals. Keyed by directed pair: ``(i, j)`` is the interval stored at vertex ``i``
        for edge ij (quadratic NURSS); cubic NURSS reads one value per edge (both orders equal).
    boundary : "edge-only" | "edge-and-corner" | "none"
    default_knot : float
        Interval of every edge end that ``knots`` leaves out.
    crease_method : "uniform" | "chaikin"

    Unused points are dropped with a warning; ``point_map`` maps given indices to kept ones (-1).
    """

    def __init__(self, points, faces, *, sharpness=None, corner_sharpness=None, knots=None,
                 boundary="edge-only", default_knot=1.0, crease_method="uniform", holes=None):
        pts = np.array(points, dtype=float, copy=True)
        if pts.ndim != 2 or pts.shape[1] != 3:
            raise CageError(f"points must be an (n, 3) array, got shape {pts.shape}")
        bad = np.flatnonzero(~np.isfinite(pts).all(axis=1))
        if len(bad):
            fail("NaN or infinite coordinates at points", bad)
        offsets, indices = _faces_to_arrays(faces)
        n = len(pts)
        topo = Topology.from_faces(n, offsets, indices)       # errors name the given indices
        used = np.zeros(n, dtype=bool)
        used[indices] = True
        point_map = np.arange(n, dtype=INDEX)
        if not used.all():
            unused = np.flatnonzero(~used)
            warnings.warn(f"dropped {len(unused)} unused points: "
                          f"{', '.join(map(str, unused[:8].tolist()))}"
                          f"{' ...' if len(unused) > 8 else ''}", stacklevel=2)
            point_map = np.full(n, -1, dtype=INDEX)
            point_map[used] = np.arange(int(used.sum()), dtype=INDEX)
            pts = pts[used]
            topo = Topology.from_faces(len(pts), offsets, point_map[indices])
        self._init(pts, topo)
        self.point_map = point_map
        self._set_options(boundary, crease_method, default_knot)
        self._set_sharpness(sharpness, point_map)
        self._set_corner_sharpness(corner_sharpness, point_map)
        self._set_knots(knots, point_map)
        self.face_holes = np.zeros(self.n_faces, dtype=bool)
        if holes:
            h = np.asarray(list(holes), dtype=np.int64)
            bad = h[(h < 0) | (h >= self.n_faces)]
            if len(bad):
                fail("hole faces out of range", bad)
            self.face_holes[h] = True

    # ---- internal construction ----------------------------------------------------------------
    def _init(self, points, topology):
        self._edge_sharpness = self._vertex_sharpness = self._edge_knots = None
        self._face_holes = None
        self._points = points
        self.topology = topology
        self.normals = None
        self.point_map = None

    def _set_options(self, boundary, crease_method, default_knot):
        if boundary not in BOUNDARY_MODES:
            raise CageError(f"unknown boundary mode {boundary!r}; use one of {BOUNDARY_MODES}")
        if crease_method not in CREASE_METHODS:
            raise CageError(f"unknown crease method {crease_method!r}; use one of {CREASE_METHODS}")
        default_knot = float(default_knot)
        if not (math.isfinite(default_knot) and default_knot >= 0):
            raise CageError(f"default_knot must be finite and >= 0, got {default_knot}")
        self.boundary = boundary
        self.crease_method = crease_method
        self.default_knot = default_knot

    def _edge_ids(self, pairs, point_map, what):
        mapped = np.where((pairs >= 0) & (pairs < len(point_map)), point_map[np.clip(
            pairs, 0, len(point_map) - 1)], -1)
        ids = self.topology.edge_lookup(mapped)
        bad = np.flatnonzero(ids < 0)
        if len(bad):
            fail(f"{what} keyed to pairs that are not edges of the cage", pairs[bad])
        return ids

    def _set_sharpness(self, sharpness, point_map):
        self.edge_sharpness = np.zeros(self.n_edges)
        pairs, values = _pairs_values(sharpness, "sharpness")
        if len(pairs) == 0:
            return
        bad = np.flatnonzero(np.isnan(values) | (values < 0))
        if len(bad):
            fail("sharpness must be >= 0 (inf allowed) on edges", pairs[bad])
        ids = self._edge_ids(pairs, point_map, "sharpness")
        self.edge_sharpness[ids] = values

    def _set_corner_sharpness(self, corner, point_map):
        self.vertex_sharpness = np.zeros(self.n_vertices)
        if not corner:
            return
        items = list(dict(corner).items())
        try:
            idx = np.array([int(k) for k, _ in items], dtype=np.int64)
            val = np.array([float(v) for _, v in items])
        except (TypeError, ValueError):
            raise CageError("corner_sharpness must map vertex indices to numbers") from None
        out = (idx < 0) | (idx >= len(point_map))
        if out.any():
            fail("corner sharpness keyed to vertices out of range", idx[out])
        mapped = point_map[idx]
        if (mapped < 0).any():
            fail("corner sharpness keyed to unused vertices", idx[mapped < 0])
        bad = np.isnan(val) | (val < 0)
        if bad.any():
            fail("corner sharpness must be >= 0 (inf allowed) at vertices", idx[bad])
        self.vertex_sharpness[mapped] = val

    def _set_knots(self, knots, point_map):
        self.edge_knots = np.full((self.n_edges, 2), np.nan)
        pairs, values = _pairs_values(knots, "knots")
        if len(pairs) == 0:
            return
        bad = np.flatnonzero(~np.isfinite(values) | (values < 0))
        if len(bad):
            fail("knot intervals must be finite and >= 0 on edges", pairs[bad])
        ids = self._edge_ids(pairs, point_map, "knot intervals")
        start = point_map[pairs[:, 0]]
        end = np.where(self.topology.edge_vertices[ids, 0] == start, 0, 1)
        self.edge_knots[ids, end] = values

    @classmethod
    def from_topology(cls, points, topology, *, edge_sharpness=None, vertex_sharpness=None,
                      edge_knots=None, boundary="edge-only", crease_method="uniform",
                      default_knot=1.0, face_holes=None):
        """A cage from arrays already known to be valid (a refined level). No checks."""
        self = cls.__new__(cls)
        self._init(points, topology)
        self.boundary = boundary
        self.crease_method = crease_method
        self.default_knot = default_knot
        # None stands for the default (no sharpness, knots unset, no holes), made on first use
        self._edge_sharpness = edge_sharpness
        self._vertex_sharpness = vertex_sharpness
        self._edge_knots = edge_knots
        self._face_holes = face_holes
        return self

    def with_points(self, points, check=True):
        """The same cage (topology, sharpness, knots) with other points (copied and checked;
        ``check=False`` takes an (n, 3) float array as it is, e.g. one just computed)."""
        if not check:
            return Cage.from_topology(points, self.topology, **self._attributes())
        points = np.asarray(points, dtype=float)
        if points.shape != (self.n_vertices, 3):
            raise CageError(f"expected {self.n_vertices} points, got shape {points.shape}")
        bad = np.flatnonzero(~np.isfinite(points).all(axis=1))
        if len(bad):
            fail("NaN or infinite coordinates at points", bad)
        return Cage.from_topology(points.copy(), self.topology, **self._attributes())

    def _attributes(self):
        return dict(edge_sharpness=self._edge_sharpness, vertex_sharpness=self._vertex_sharpness,
                    edge_knots=self._edge_knots, boundary=self.boundary,
                    crease_method=self.crease_method, default_knot=self.default_knot,
                    face_holes=self._face_holes)

    # ---- per-element attributes (arrays aligned with edges, vertices, faces) ------------------
    @property
    def edge_sharpness(self):
        """(n_e,) sharpness of each edge of ``edges`` (0 smooth, inf infinitely sharp)."""
        if self._edge_sharpness is None:
            self._edge_sharpness = np.zeros(self.n_edges)
        return self._edge_sharpness

    @edge_sharpness.setter
    def edge_sharpness(self, value):
        self._edge_sharpness = value

    @property
    def vertex_sharpness(self):
        """(n_v,) corner sharpness of each vertex."""
        if self._vertex_sharpness is None:
            self._vertex_sharpness = np.zeros(self.n_vertices)
        return self._vertex_sharpness

    @vertex_sharpness.setter
    def vertex_sharpness(self, value):
        self._vertex_sharpness = value

    @property
    def edge_knots(self):
        """(n_e, 2) knot interval at each end of each edge (NaN: not set, ``default_knot``)."""
        if self._edge_knots is None:
            self._edge_knots = np.full((self.n_edges, 2), np.nan)
        return self._edge_knots

    @edge_knots.setter
    def edge_knots(self, value):
        self._edge_knots = value

    @property
    def face_holes(self):
        """(n_f,) bool: faces kept in the topology but not part of the surface."""
        if self._face_holes is None:
            self._face_holes = np.zeros(self.n_faces, dtype=bool)
        return self._face_holes

    @face_holes.setter
    def face_holes(self, value):
        self._face_holes = value

    @property
    def has_knots(self):
        """Whether any knot interval was set (else every interval is ``default_knot``)."""
        return self._edge_knots is not None and not np.isnan(self._edge_knots).all()

    # ---- accessors --------------------------------------------------------------------------
    @property
    def points(self):
        return self._points

    @property
    def faces(self):
        return self.topology.faces_list()

    @property
    def face_sizes(self):
        return self.topology.face_sizes

    @property
    def face_offsets(self):
        return self.topology.face_offsets

    @property
    def face_indices(self):
        return self.topology.face_indices

    @property
    def n_vertices(self):
        return self.topology.n_vertices

    @property
    def n_faces(self):
        return self.topology.n_faces

    @property
    def n_edges(self):
        return self.topology.n_edges

    @property
    def edges(self):
        return self.topology.edge_vertices

    @property
    def boundary_edges(self):
        return self.topology.edge_vertices[self.topology.boundary_edge_mask]

    @property
    def valence(self):
        return self.topology.valence

    @property
    def euler_characteristic(self):
        return self.n_vertices - self.n_edges + self.n_faces

    @property
    def sharpness(self):
        """``{(i, j): s}`` of the edges with nonzero sharpness (i, j as in ``edges``)."""
        ids = np.flatnonzero(self.edge_sharpness > 0)
        ev = self.edges[ids].tolist()
        return {(a, b): float(s) for (a, b), s in zip(ev, self.edge_sharpness[ids].tolist())}

    @property
    def corner_sharpness(self):
        ids = np.flatnonzero(self.vertex_sharpness > 0)
        return {int(i): float(s) for i, s in zip(ids.tolist(), self.vertex_sharpness[ids].tolist())}

    @property
    def knots(self):
        """``{(i, j): d}`` of the knot intervals that were set (directed, as given)."""
        out = {}
        ev = self.edges
        for end in (0, 1):
            ids = np.flatnonzero(~np.isnan(self.edge_knots[:, end]))
            a, b = ev[ids, end].tolist(), ev[ids, 1 - end].tolist()
            for i, j, d in zip(a, b, self.edge_knots[ids, end].tolist()):
                out[(i, j)] = d
        return out

    def resolved_knots(self):
        """(n_e, 2) knot intervals with ``default_knot`` filled in where none was set."""
        return np.where(np.isnan(self.edge_knots), self.default_knot, self.edge_knots)

    def edge_knot(self):
        """One interval per edge (cubic NURSS); both ends set to different values is an error."""
        k = self.edge_knots
        both = ~np.isnan(k).any(axis=1)
        bad = np.flatnonzero(both & (k[:, 0] != k[:, 1]))
        if len(bad):
            fail("cubic knot intervals differ between (i, j) and (j, i) on edges", self.edges[bad])
        one = np.where(np.isnan(k[:, 0]), k[:, 1], k[:, 0])
        return np.where(np.isnan(one), self.default_knot, one)

    def triangles(self):
        """(t, 3) fan triangulation without added points (for Mesh hand-over)."""
        return self.topology.triangles()

    def bounding_size(self):
        p = self._points
        return float(np.linalg.norm(p.max(axis=0) - p.min(axis=0))) if len(p) else 0.0

    def edge_ids(self, pairs):
        """Edge index (into ``edges``) of each vertex pair, either order; -1 where not an edge."""
        return self.topology.edge_lookup(pairs)

    @property
    def n_boundary_loops(self):
        """Number of closed loops of boundary edges."""
        return _count_boundary_loops(self.topology)

    def genus(self):
        """Genus of a connected orientable surface, counting boundary loops."""
        return (2 - self.euler_characteristic - self.n_boundary_loops) // 2

    def __repr__(self):
        return (f"<Cage {self.n_vertices} vertices, {self.n_edges} edges, {self.n_faces} faces, "
                f"boundary={self.boundary}>")

    # ---- I/O ---------------------------------------------------------------------------------
    @classmethod
    def from_file(cls, path, **options):
        from . import io
        return io.read(path, **options)

    def write(self, path):
        from . import io
        io.write(self, path)


def _count_boundary_loops(t):
    """Number of boundary loops (cycles of boundary half-edges)."""
    bd = np.flatnonzero(t.he_twin < 0)
    if len(bd) == 0:
        return 0
    # next boundary half-edge after b: rotate clockwise around its tip until the boundary
    nxt = np.full(t.n_halfedges, -1, dtype=INDEX)
    start_of = np.full(t.n_vertices, -1, dtype=INDEX)
    start_of[t.face_indices[bd]] = bd
    nxt[bd] = start_of[t.he_tip[bd]]
    label = np.full(t.n_halfedges, -1, dtype=INDEX)
    label[bd] = bd
    # pointer doubling: label = min over the cycle
    jump = nxt.copy()
    for _ in range(int(np.ceil(np.log2(len(bd) + 1))) + 1):
        label[bd] = np.minimum(label[bd], label[jump[bd]])
        jump[bd] = jump[jump[bd]]
    return int(len(np.unique(label[bd])))
