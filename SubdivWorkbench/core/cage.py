"""The control cage: points, polygons, per-edge sharpness and knot spacings, validated once."""

import itertools
import math
import numbers
import warnings

import numpy as np

from .errors import CageError, fail
from .topology import INDEX, Topology

BOUNDARY_MODES = ("edge-only", "edge-and-corner", "none")
CREASE_METHODS = ("uniform", "chaikin")
INFINITE_SHARPNESS = 10.0     # OpenSubdiv: sharpness >= 10 is infinitely sharp


#: indices beyond this are refused before any arithmetic on them (no int64 overflow)
_MAX_INDEX = 2 ** 53


def _index_array(values, what):
    """An int64 copy of the integer (or integral float) array ``values``; :class:`CageError` for
    booleans, strings, complex, masked or non-integral values."""
    if np.ma.isMaskedArray(values) and np.ma.getmaskarray(values).any():
        raise CageError(f"{what} has masked entries")
    arr = np.asarray(values)
    kind = arr.dtype.kind
    if kind in "iu":
        if arr.size and kind == "u" and arr.max() > _MAX_INDEX:
            raise CageError(f"{what}: index {int(arr.max())} is out of range")
        return arr.astype(np.int64).ravel()
    if kind == "f":
        flat = arr.ravel()
        bad = np.flatnonzero(~np.isfinite(flat) | (flat != np.round(flat))
                             | (np.abs(flat) > _MAX_INDEX))
        if len(bad):
            raise CageError(f"{what}: {flat[bad[0]]!r} (entry {int(bad[0])}) is not a vertex index")
        return flat.astype(np.int64)
    names = {"b": "booleans", "U": "strings", "S": "bytes", "c": "complex numbers",
             "O": "objects", "M": "dates", "m": "time spans", "V": "records"}
    raise CageError(f"{what} must be integer vertex indices, not {names.get(kind, arr.dtype)}")


def _faces_to_arrays(faces):
    """Faces as ``(offsets, indices)``; accepts a list of index sequences, an (f, k) integer
    array or an ``(offsets, indices)`` pair. Booleans, strings and non-integral numbers are
    refused (never reinterpreted)."""
    if isinstance(faces, (str, bytes)):
        raise CageError(f"faces must be a sequence of index sequences, not a string {faces!r}")
    if isinstance(faces, tuple) and len(faces) == 2 and isinstance(faces[0], np.ndarray) \
            and faces[0].ndim == 1 and isinstance(faces[1], np.ndarray):
        offsets = _index_array(faces[0], "face offsets")
        indices = _index_array(faces[1], "face indices")
        if len(offsets) == 0 or offsets[0] != 0 or (np.diff(offsets) < 0).any() \
                or offsets[-1] != len(indices):
            raise CageError("face offsets must start at 0, not decrease and end at the number "
                            f"of face indices ({len(indices)})")
        return offsets, indices
    if isinstance(faces, np.ndarray) and faces.ndim == 2:
        k = faces.shape[1]
        return k * np.arange(len(faces) + 1, dtype=np.int64), _index_array(faces, "faces")
    if isinstance(faces, np.ndarray) and faces.ndim != 1:
        raise CageError(f"faces must be an (f, k) array or a sequence of faces, got shape "
                        f"{faces.shape}")
    try:
        faces = list(faces)
    except TypeError:
        raise CageError(f"faces must be a sequence of index sequences, got "
                        f"{type(faces).__name__}") from None
    try:                      # the common case, done by numpy's and itertools' own loops
        containers = set(map(type, faces))
        if any(issubclass(t, (str, bytes, dict, set, frozenset)) for t in containers):
            raise TypeError
        sizes = np.fromiter(map(len, faces), dtype=np.int64, count=len(faces))
        types = set(map(type, itertools.chain.from_iterable(faces)))
        if not all(_is_index_type(t) for t in types):
            raise TypeError
        values = np.fromiter(itertools.chain.from_iterable(faces), dtype=float,
                             count=int(sizes.sum()))
        if not (np.isfinite(values) & (values == np.round(values))
                & (np.abs(values) <= _MAX_INDEX)).all():
            raise ValueError
    except (TypeError, ValueError, OverflowError):
        bad = next((i for i, f in enumerate(faces) if not _is_index_sequence(f)), 0)
        raise CageError(f"face {bad} is not a sequence of vertex indices: "
                        f"{_short_repr(faces[bad]) if faces else '[]'}", [bad]) from None
    offsets = np.zeros(len(sizes) + 1, dtype=np.int64)
    np.cumsum(sizes, out=offsets[1:])
    return offsets, values.astype(np.int64)


def _short_repr(x, limit=60):
    text = repr(x)
    return text if len(text) <= limit else text[:limit] + "..."


def _is_index_type(t):
    return issubclass(t, (numbers.Integral, float, np.floating)) \
        and not issubclass(t, (bool, np.bool_))


def _is_index_sequence(face):
    try:
        if isinstance(face, (str, bytes, dict, set, frozenset)):
            return False
        return all(_is_index_type(type(v)) and float(v) == int(v) and abs(v) <= _MAX_INDEX
                   for v in face)
    except (TypeError, ValueError, OverflowError):
        return False


def _is_number(v):
    return isinstance(v, (numbers.Real, np.floating, np.integer)) \
        and not isinstance(v, (bool, np.bool_))


def _vertex_number(v, what, key):
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (numbers.Integral, np.integer)):
        raise CageError(f"{what}: key {key!r} is not made of vertex numbers (ints)")
    v = int(v)
    if abs(v) > _MAX_INDEX:
        raise CageError(f"{what}: key {key!r}: vertex {v} is out of range")
    return v


def _pair_key(k, what):
    """``(i, j)`` from a key: a pair of ints (tuple, list, array) or the text ``"i-j"``."""
    if isinstance(k, str):
        parts = k.split("-")
        if len(parts) != 2 or not all(p.strip().isdecimal() for p in parts):
            raise CageError(f"{what}: key {k!r} is not a vertex pair (i, j) or 'i-j'")
        return int(parts[0]), int(parts[1])
    if isinstance(k, np.ndarray):
        k = k.tolist()
    if not isinstance(k, (tuple, list)) or len(k) != 2:
        raise CageError(f"{what}: key {k!r} is not a vertex pair (i, j)")
    return _vertex_number(k[0], what, k), _vertex_number(k[1], what, k)


def _pairs_values(mapping, what):
    """``{(i, j): value}`` as an (k, 2) int array and a (k,) float array, keys and values
    checked strictly (a key that is not a pair of ints, a value that is not a real number:
    :class:`CageError` naming it)."""
    if mapping is None:
        return np.zeros((0, 2), dtype=INDEX), np.zeros(0)
    if not isinstance(mapping, dict):
        try:
            mapping = dict(mapping)
        except (TypeError, ValueError):
            raise CageError(f"{what} must map vertex pairs (i, j) to numbers") from None
    if not mapping:
        return np.zeros((0, 2), dtype=INDEX), np.zeros(0)
    items = list(mapping.items())
    pairs = np.array([_pair_key(k, what) for k, _ in items], dtype=np.int64).reshape(-1, 2)
    for k, v in items:
        if not _is_number(v):
            raise CageError(f"{what}[{k!r}] = {v!r} is not a number")
    values = np.array([float(v) for _, v in items], dtype=float)
    return pairs, values


def _refuse_conflicts(ids, values, pairs, what):
    """Two keys naming one edge (end) with different values: which wins would depend on the
    order of the dictionary, so refuse."""
    if len(ids) < 2:
        return
    order = np.lexsort((values, ids))
    si, sv = ids[order], values[order]
    clash = np.flatnonzero((si[1:] == si[:-1]) & (sv[1:] != sv[:-1]) & ~(np.isnan(sv[1:])
                                                                        & np.isnan(sv[:-1])))
    if len(clash):
        a, b = order[clash[0]], order[clash[0] + 1]
        raise CageError(f"{what} given twice with different values for one edge: "
                        f"{tuple(pairs[a].tolist())} = {values[a]!r} and "
                        f"{tuple(pairs[b].tolist())} = {values[b]!r}", [pairs[a], pairs[b]])


def _points_array(points):
    """(n, 3) float64 copy of ``points``; complex, masked, boolean or text input refused."""
    if np.ma.isMaskedArray(points) and np.ma.getmaskarray(points).any():
        raise CageError("points has masked entries")
    try:
        arr = np.asarray(points)
    except (TypeError, ValueError):
        raise CageError("points must be an (n, 3) array of numbers") from None
    kind = arr.dtype.kind
    if kind == "O":
        flat = arr.ravel().tolist()
        if not all(_is_number(v) for v in flat):
            raise CageError("points must be an (n, 3) array of real numbers (ragged, or holding "
                            "other objects)")
    elif kind not in "iuf":
        names = {"b": "booleans", "U": "strings", "S": "bytes", "c": "complex numbers"}
        raise CageError(f"points must be real numbers, not {names.get(kind, arr.dtype)}")
    try:
        return np.array(arr, dtype=float, copy=True)
    except (TypeError, ValueError, OverflowError):
        raise CageError("points must be an (n, 3) array of real numbers") from None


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
        pts = _points_array(points)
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
        if holes is not None:
            try:
                scalar = np.ndim(holes) == 0
            except (TypeError, ValueError):       # ragged ([[], [0]]): refused just below
                scalar = False
            if isinstance(holes, (str, bytes, dict)) or scalar \
                    and not isinstance(holes, (set, frozenset)):
                raise CageError(f"holes must be a sequence of face numbers, got {holes!r}")
            if not isinstance(holes, np.ndarray):
                try:
                    holes = np.array(list(holes))
                except (TypeError, ValueError):
                    raise CageError(f"holes must be face numbers, got {holes!r}") from None
            if holes.ndim > 1:
                raise CageError(f"holes must be a flat sequence of face numbers, got shape "
                                f"{holes.shape}")
            h = _index_array(holes, "holes")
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
        if not _is_number(default_knot):
            raise CageError(f"default_knot must be a number, got {default_knot!r}")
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
        _refuse_conflicts(ids, values, pairs, "sharpness")
        self.edge_sharpness[ids] = values

    def _set_corner_sharpness(self, corner, point_map):
        self.vertex_sharpness = np.zeros(self.n_vertices)
        if not corner:
            return
        try:
            items = list(dict(corner).items())
        except (TypeError, ValueError):
            raise CageError("corner_sharpness must map vertex indices to numbers") from None
        for k, v in items:
            _vertex_number(k, "corner_sharpness", k)
            if not _is_number(v):
                raise CageError(f"corner_sharpness[{k!r}] = {v!r} is not a number")
        idx = np.array([int(k) for k, _ in items], dtype=np.int64)
        val = np.array([float(v) for _, v in items])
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
        _refuse_conflicts(2 * ids + end, values, pairs, "knot intervals")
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
        points = _points_array(points)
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
