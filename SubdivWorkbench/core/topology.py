"""Half-edge topology as integer arrays, and its refinement by index arithmetic.

Half-edge ``h`` is position ``h`` in ``face_indices``: it leaves vertex ``face_indices[h]`` and
belongs to face ``he_face[h]``, which traverses it before ``he_next[h]``. Edge ``e`` joins
``edge_vertices[e, 0] -> edge_vertices[e, 1]``, the direction of its half-edge ``edge_he[e, 0]``;
``edge_he[e, 1]`` is the twin, or -1 on a boundary.

Only the cage is sorted (``np.unique`` on edge keys, once). The topology of every refined level
follows from its parent by index arithmetic: see :func:`refine_primal` (Catmull-Clark, quad split)
and :func:`refine_dual` (Doo-Sabin).
"""

import numpy as np

from ._jit import njit
from .errors import fail

INDEX = np.int32        # index arrays; keys of vertex pairs are made in int64 (see _key)


def _key(a, b, n):
    """One int64 per vertex pair ``(a, b)``."""
    return a.astype(np.int64) * n + b


class Topology:
    """Connectivity of a polygon mesh, all arrays (see the module docstring).

    Build one from faces with :meth:`from_faces` (validates, SPEC §9) or from a parent level with
    :func:`refine_primal` / :func:`refine_dual` (valid by construction).
    """

    def __init__(self, n_vertices, face_offsets, face_indices, he_twin, edge_he, n_edges=None,
                 lazy=None):
        self.n_vertices = int(n_vertices)
        self.face_offsets = face_offsets
        self.face_indices = face_indices
        self._he_twin = he_twin
        self._edge_he = edge_he
        self._lazy = lazy                 # () -> (he_twin, edge_he), for a level built on demand
        self.n_faces = len(face_offsets) - 1
        self.n_halfedges = len(face_indices)
        self.n_edges = len(edge_he) if n_edges is None else int(n_edges)
        self._cache = {}

    def _resolve(self):
        if self._lazy is not None:
            built = self._lazy()        # (he_twin, edge_he[, he_edge])
            self._he_twin = built[0]
            if self._edge_he is None:
                self._edge_he = built[1]
            if len(built) > 2:
                self._cache["he_edge"] = built[2]
            self._lazy = None

    @property
    def he_twin(self):
        self._resolve()
        if self._he_twin is None and self._edge_he is not None:    # a builder that left it out
            self._he_twin = twins_from_edges(self._edge_he, self.n_halfedges)
        return self._he_twin

    @he_twin.setter
    def he_twin(self, value):
        self._he_twin = value

    @property
    def edge_he(self):
        if self._edge_he is None:
            self._resolve()
        return self._edge_he

    @edge_he.setter
    def edge_he(self, value):
        self._edge_he = value

    # ---- construction -----------------------------------------------------------------------
    @classmethod
    def from_faces(cls, n_vertices, face_offsets, face_indices):
        """Validate a polygon soup (SPEC §9) and build its half-edge arrays."""
        face_offsets = np.asarray(face_offsets, dtype=np.int64)
        face_indices = np.asarray(face_indices, dtype=np.int64)
        sizes = np.diff(face_offsets)
        if len(sizes) == 0:
            fail("the cage has no faces", [])
        small = np.flatnonzero(sizes < 3)
        if len(small):
            fail("faces with fewer than 3 points", small)
        face = np.repeat(np.arange(len(sizes), dtype=INDEX), sizes)
        bad = np.flatnonzero((face_indices < 0) | (face_indices >= n_vertices))
        if len(bad):
            fail(f"vertex index out of range 0..{n_vertices - 1} in faces", np.unique(face[bad]))
        face_offsets = face_offsets.astype(INDEX)
        face_indices = face_indices.astype(INDEX)
        face = face.astype(INDEX)
        n = max(int(n_vertices), 1)
        corner_key = _key(face, face_indices, n)
        order = np.sort(corner_key)
        rep = order[1:][order[1:] == order[:-1]]
        if len(rep):
            fail("repeated vertex in faces", np.unique(rep // n))

        he = np.arange(len(face_indices), dtype=INDEX)
        start = face_offsets[face]
        nxt = np.where(he + 1 == face_offsets[face + 1], start, he + 1)
        a, b = face_indices, face_indices[nxt]
        directed = _key(a, b, n)
        order = np.argsort(directed, kind="stable")
        sd = directed[order]
        dup = np.flatnonzero(sd[1:] == sd[:-1])
        if len(dup):
            undirected = _key(np.minimum(a, b), np.maximum(a, b), n)
            counts = np.unique(undirected, return_counts=True)
            over = counts[0][counts[1] > 2]
            if len(over):
                fail("non-manifold edges (more than two faces)", [(k // n, k % n) for k in over])
            keys = sd[dup]
            fail("inconsistent orientation: two faces traverse these edges in the same direction",
                 [(k // n, k % n) for k in keys])
        # twin of a->b is b->a
        reverse = _key(b, a, n)
        pos = np.searchsorted(sd, reverse)
        pos = np.minimum(pos, len(sd) - 1)
        found = sd[pos] == reverse
        twin = np.where(found, order[pos], -1).astype(INDEX)
        # one edge per pair: the half-edge with a<b, or the only one on a boundary
        primary = (twin < 0) | (a < b)
        e0 = np.flatnonzero(primary).astype(INDEX)
        edge_he = np.stack([e0, twin[e0]], axis=1)   # INDEX like every level's (one kernel type)
        topo = cls(n_vertices, face_offsets, face_indices, twin, edge_he)
        topo._check_manifold_vertices()
        return topo

    @classmethod
    def from_faces_unchecked(cls, n_vertices, face_offsets, face_indices):
        """Half-edge arrays of faces known to be valid (a refined level): twins by one sort."""
        face_offsets = np.asarray(face_offsets, dtype=INDEX)
        face_indices = np.asarray(face_indices, dtype=INDEX)
        n = max(int(n_vertices), 1)
        t = cls(n_vertices, face_offsets, face_indices, None, np.empty((0, 2), dtype=INDEX))
        a, b = face_indices, t.he_tip
        directed = _key(a, b, n)
        order = np.argsort(directed)
        sd = directed[order]
        reverse = _key(b, a, n)
        pos = np.minimum(np.searchsorted(sd, reverse), len(sd) - 1)
        t.he_twin = np.where(sd[pos] == reverse, order[pos], -1).astype(INDEX)
        e0 = np.flatnonzero((t.he_twin < 0) | (a < b)).astype(INDEX)
        t.edge_he = np.stack([e0, t.he_twin[e0]], axis=1)
        t.n_edges = len(e0)
        return t

    def _check_manifold_vertices(self):
        """Every vertex's corners must form one fan (SPEC §9, non-manifold vertex)."""
        corners = np.bincount(self.face_indices, minlength=self.n_vertices)
        he_out_bd = np.flatnonzero(self.he_twin < 0)
        n_bd_out = np.bincount(self.face_indices[he_out_bd], minlength=self.n_vertices)
        bad = np.flatnonzero(n_bd_out > 1)
        if len(bad):
            fail("non-manifold vertices (several fans of faces meet there)", bad)
        ring = self.vertex_rings()
        reached = np.diff(ring[0])
        bad = np.flatnonzero(reached != corners)
        if len(bad):
            fail("non-manifold vertices (several fans of faces meet there)", bad)

    # ---- per half-edge ------------------------------------------------------------------------
    def _get(self, key, build):
        value = self._cache.get(key)
        if value is None:
            value = self._cache[key] = build()
        return value

    @property
    def face_sizes(self):
        return self._get("sizes", lambda: np.diff(self.face_offsets))

    @property
    def is_quad(self):
        return self._get("quad", lambda: bool(np.all(self.face_sizes == 4)))

    @property
    def he_face(self):
        def build():
            if self.is_quad:
                return np.arange(self.n_halfedges, dtype=INDEX) >> 2
            return np.repeat(np.arange(self.n_faces, dtype=INDEX), self.face_sizes)
        return self._get("he_face", build)

    @property
    def he_next(self):
        def build():
            he = np.arange(self.n_halfedges, dtype=INDEX)
            if self.is_quad:
                return (he & ~3) | ((he + 1) & 3)
            f = self.he_face
            return np.where(he + 1 == self.face_offsets[f + 1], self.face_offsets[f], he + 1)
        return self._get("he_next", build)

    @property
    def he_prev(self):
        def build():
            he = np.arange(self.n_halfedges, dtype=INDEX)
            if self.is_quad:
                return (he & ~3) | ((he + 3) & 3)
            f = self.he_face
            return np.where(he == self.face_offsets[f], self.face_offsets[f + 1] - 1, he - 1)
        return self._get("he_prev", build)

    @property
    def he_vertex(self):
        """Origin vertex of each half-edge (the same array as ``face_indices``)."""
        return self.face_indices

    @property
    def he_tip(self):
        """Destination vertex of each half-edge."""
        return self._get("he_tip", lambda: self.face_indices[self.he_next])

    @property
    def he_edge(self):
        self._resolve()

        def build():
            out = np.empty(self.n_halfedges, dtype=INDEX)
            ids = np.arange(self.n_edges, dtype=INDEX)
            out[self.edge_he[:, 0]] = ids
            inner = self.edge_he[:, 1] >= 0
            out[self.edge_he[inner, 1]] = ids[inner]
            return out
        return self._get("he_edge", build)

    @property
    def he_rot(self):
        """Next spoke counter-clockwise around the origin: ``twin(prev(h))`` (-1 past a boundary)."""
        return self._get("he_rot", lambda: self.he_twin[self.he_prev])

    @property
    def he_rot_cw(self):
        """Next spoke clockwise around the origin: ``next(twin(h))`` (-1 past a boundary)."""
        def build():
            t = self.he_twin
            return np.where(t >= 0, self.he_next[np.maximum(t, 0)], -1)
        return self._get("he_rot_cw", build)

    # ---- per edge / vertex --------------------------------------------------------------------
    @property
    def edge_vertices(self):
        def build():
            h = self.edge_he[:, 0]
            return np.stack([self.face_indices[h], self.he_tip[h]], axis=1)
        return self._get("edge_vertices", build)

    @property
    def edge_faces(self):
        """(n_e, 2) faces on either side (the second -1 on a boundary)."""
        def build():
            f = self.he_face
            h1 = self.edge_he[:, 1]
            return np.stack([f[self.edge_he[:, 0]], np.where(h1 >= 0, f[np.maximum(h1, 0)], -1)], 1)
        return self._get("edge_faces", build)

    @property
    def boundary_edge_mask(self):
        return self._get("bd_edges", lambda: self.edge_he[:, 1] < 0)

    @property
    def valence(self):
        """Number of incident edges of each vertex."""
        return self._get("valence", lambda: np.bincount(
            self.edge_vertices.ravel(), minlength=self.n_vertices))

    @property
    def vertex_face_count(self):
        return self._get("vfc", lambda: np.bincount(self.face_indices, minlength=self.n_vertices))

    @property
    def boundary_vertex_mask(self):
        def build():
            m = np.zeros(self.n_vertices, dtype=bool)
            m[self.edge_vertices[self.boundary_edge_mask].ravel()] = True
            return m
        return self._get("bd_vertices", build)

    def vertex_rings(self):
        """Corners of each vertex in counter-clockwise order.

        Returns ``(offsets, corners)``: the outgoing half-edges of vertex ``v`` are
        ``corners[offsets[v]:offsets[v+1]]``, starting on a boundary at the outgoing boundary
        half-edge. A vertex's last spoke on a boundary is the incoming boundary edge
        ``prev(corners[offsets[v+1]-1])``. A fan that is not reached (non-manifold vertex) is left
        out, which :meth:`from_faces` checks.
        """
        def build():
            nv, nh = self.n_vertices, self.n_halfedges
            he = np.arange(nh, dtype=INDEX)
            start = np.full(nv, -1, dtype=INDEX)
            start[self.face_indices[::-1]] = he[::-1]          # any corner
            bd = np.flatnonzero(self.he_twin < 0)
            start[self.face_indices[bd]] = bd                   # the boundary one where it exists
            count = np.bincount(self.face_indices, minlength=nv)
            rot = self.he_rot
            pos = np.full(nh, -1, dtype=INDEX)
            cur = start.copy()
            active = np.flatnonzero(cur >= 0)
            k = 0
            while len(active):
                pos[cur[active]] = k
                nxt = rot[cur[active]]
                keep = (nxt >= 0) & (k + 1 < count[active])
                keep &= pos[np.maximum(nxt, 0)] < 0
                active = active[keep]
                cur[active] = nxt[keep]
                k += 1
            reached = pos >= 0
            origin = self.face_indices[reached]
            hs = he[reached]
            order = np.lexsort((pos[reached], origin))
            ring_count = np.bincount(origin, minlength=nv)
            offsets = np.zeros(nv + 1, dtype=INDEX)
            np.cumsum(ring_count, out=offsets[1:])
            return offsets, hs[order], pos
        builder = getattr(self, "_ring_builder", None)
        value = self._get("rings", build if builder is None else builder)
        self._ring_builder = None
        return value[0], value[1]

    @property
    def he_ring_position(self):
        """Index of each half-edge in its origin's counter-clockwise ring."""
        offsets, corners = self.vertex_rings()
        rings = self._cache["rings"]
        if rings[2] is None:             # a builder that left it out: from the rings
            pos = np.empty(self.n_halfedges, dtype=INDEX)
            pos[corners] = np.arange(len(corners), dtype=INDEX) - np.repeat(
                offsets[:-1], np.diff(offsets))
            self._cache["rings"] = (offsets, corners, pos)
        return self._cache["rings"][2]

    def faces_list(self):
        fo, fi = self.face_offsets, self.face_indices.tolist()
        return [tuple(fi[fo[i]:fo[i + 1]]) for i in range(self.n_faces)]

    def triangles(self):
        """Fan triangulation of every face, no added points: (t, 3) int array."""
        sizes = self.face_sizes
        fo = self.face_offsets
        n_tri = sizes - 2
        tri_face = np.repeat(np.arange(self.n_faces, dtype=INDEX), n_tri)
        first = np.zeros(self.n_faces + 1, dtype=INDEX)
        np.cumsum(n_tri, out=first[1:])
        k = np.arange(len(tri_face), dtype=INDEX) - first[tri_face]
        base = fo[tri_face]
        fi = self.face_indices
        return np.stack([fi[base], fi[base + k + 1], fi[base + k + 2]], axis=1)

    def edge_lookup(self, pairs):
        """Edge id of each vertex pair (either order), -1 where the pair is not an edge."""
        pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
        ev = self.edge_vertices
        n = max(self.n_vertices, 1)
        keys = self._get("edge_keys", lambda: _key(np.minimum(ev[:, 0], ev[:, 1]),
                                                   np.maximum(ev[:, 0], ev[:, 1]), n))
        order = self._get("edge_key_order", lambda: np.argsort(keys))
        sk = keys[order]
        ok = (pairs >= 0).all(1) & (pairs < n).all(1)
        q = _key(np.minimum(pairs[:, 0], pairs[:, 1]), np.maximum(pairs[:, 0], pairs[:, 1]), n)
        pos = np.minimum(np.searchsorted(sk, q), max(len(sk) - 1, 0))
        hit = ok & (sk[pos] == q)
        return np.where(hit, order[pos], -1)


def refine_primal(t):
    """Quad split (Catmull-Clark topology) by index arithmetic.

    Child vertices: the ``n_v`` old vertices, then one per edge (``n_v + e``), then one per face
    (``n_v + n_e + f``). Child face ``h`` is the quad of old corner ``h``:
    ``(V, E(h), F, E(prev h))``, with child half-edges ``4h .. 4h+3``. Old edge ``e`` splits into
    child edges ``2e`` (at ``edge_vertices[e, 0]``) and ``2e + 1``; the edge from ``E(h)`` to ``F``
    is child edge ``2 n_e + h``.

    The child's face indices, edges (``edge_he``) and half-edge edges (``he_edge``) are filled by
    one kernel (:func:`_split_kernel`) from the parent's face indices and edges; its twins only
    when asked (from its edges), its rings from the parent's (:func:`_primal_child_rings`).
    """
    nv, ne, nh = t.n_vertices, t.n_edges, t.n_halfedges
    quad = t.is_quad
    none = np.zeros(0, dtype=INDEX)
    nxt = none if quad else t.he_next
    prv = none if quad else t.he_prev
    fface = none if quad else t.he_face
    pfi, phe, pedge = t.face_indices, t.he_edge, t.edge_he
    fi = np.empty(4 * nh, dtype=INDEX)
    _split_faces(quad, pfi, prv, fface, phe, nv, ne, fi)

    def edges():                    # captures arrays only, so the parent level can be freed
        cedge = np.empty((2 * ne + nh, 2), dtype=INDEX)
        che = np.empty(4 * nh, dtype=INDEX)
        _split_edges(quad, nxt, prv, phe, pedge, ne, cedge, che)
        return None, cedge, che           # twins from the edges when asked (he_twin)

    offsets = 4 * np.arange(nh + 1, dtype=INDEX)
    child = Topology(nv + ne + t.n_faces, offsets, fi, None, None, n_edges=2 * ne + nh,
                     lazy=edges)
    child._cache["quad"] = True
    # boundaries by arithmetic too (old boundary vertices, points of boundary edges), so a last
    # level with nothing sharp needs no twins
    bd_e = t.boundary_edge_mask
    child._cache["bd_vertices"] = np.concatenate([t.boundary_vertex_mask, bd_e,
                                                  np.zeros(t.n_faces, dtype=bool)])
    child._cache["bd_edges"] = np.concatenate([np.repeat(bd_e, 2), np.zeros(nh, dtype=bool)])
    r_off, r_he = t.vertex_rings()
    sizes = t.face_sizes
    child._ring_builder = lambda: _primal_child_rings(r_off, r_he, quad, nxt, pedge, sizes,
                                                      child)
    if quad:       # what a closed smooth limit reads instead of this level's rings (QuadLimit)
        child._split_parent = (r_off, r_he, pfi, phe, pedge, nv, ne, t.n_faces)
    return child


@njit
def _split_faces(quad, fi, he_prev, he_face, he_edge, nv, ne, c_fi):
    """Child face indices of :func:`refine_primal` (previous and face by arithmetic on quads)."""
    for h in range(len(fi)):
        if quad:
            pv = (h & ~3) | ((h + 3) & 3)
            f = h >> 2
        else:
            pv, f = he_prev[h], he_face[h]
        c = 4 * h
        c_fi[c] = fi[h]
        c_fi[c + 1] = nv + he_edge[h]
        c_fi[c + 2] = nv + ne + f
        c_fi[c + 3] = nv + he_edge[pv]


@njit
def _split_edges(quad, he_next, he_prev, he_edge, edge_he, ne, c_edge, c_he_edge):
    """Child edges (``edge_he``) and half-edge edges (``he_edge``) of :func:`refine_primal`,
    each written in order: child half-edge ``4h`` lies on child edge ``2e`` of the edge ``e`` of
    ``h`` when ``h`` is its first half-edge, else ``2e + 1``; ``4h + 3`` on the other child of the
    edge of ``prev h``; ``4h + 1`` on ``2 n_e + h``, ``4h + 2`` on ``2 n_e + prev h``."""
    nh = len(he_edge)
    for h in range(nh):
        if quad:
            nx = (h & ~3) | ((h + 1) & 3)
            pv = (h & ~3) | ((h + 3) & 3)
        else:
            nx, pv = he_next[h], he_prev[h]
        e = 2 * ne + h                                  # E(h) -> F, twin F -> E(prev next h)
        c = 4 * h
        c_edge[e, 0] = c + 1
        c_edge[e, 1] = 4 * nx + 2
        eh, ep = he_edge[h], he_edge[pv]
        c_he_edge[c] = 2 * eh + (0 if edge_he[eh, 0] == h else 1)
        c_he_edge[c + 1] = e
        c_he_edge[c + 2] = 2 * ne + pv
        c_he_edge[c + 3] = 2 * ep + (1 if edge_he[ep, 0] == pv else 0)
    for e in range(ne):
        a, b = edge_he[e, 0], edge_he[e, 1]
        na = ((a & ~3) | ((a + 1) & 3)) if quad else he_next[a]
        c_edge[2 * e, 0] = 4 * a                        # u -> E
        c_edge[2 * e + 1, 0] = 4 * na + 3               # E -> w
        if b >= 0:
            nb = ((b & ~3) | ((b + 1) & 3)) if quad else he_next[b]
            c_edge[2 * e, 1] = 4 * nb + 3
            c_edge[2 * e + 1, 1] = 4 * b
        else:
            c_edge[2 * e, 1] = -1
            c_edge[2 * e + 1, 1] = -1


def twins_from_edges(edge_he, n_halfedges):
    """``he_twin`` from the ``(n_e, 2)`` half-edges of each edge (-1 on a boundary)."""
    twin = np.empty(n_halfedges, dtype=INDEX)
    _twins_kernel(edge_he, twin)
    return twin


@njit
def _twins_kernel(edge_he, twin):
    for e in range(len(edge_he)):
        a, b = edge_he[e, 0], edge_he[e, 1]
        twin[a] = b
        if b >= 0:
            twin[b] = a


def refine_dual(t):
    """Doo-Sabin topology by index arithmetic.

    Child vertices: one per old corner (half-edge ``h``: the new point of face ``he_face[h]`` at
    vertex ``he_vertex[h]``), then two per boundary half-edge ``b`` (in order of
    ``boundary = flatnonzero(twin < 0)``): ``B0`` near its origin and ``B1`` near its tip, so the
    boundary polygon is refined like a Chaikin curve. Child faces: F-faces (one per old face, same
    order), E-faces (one per old edge, boundary ones ``(c(next a), c(a), B0, B1)``), V-faces (one
    per old vertex, its corners counter-clockwise, plus ``B0``/``B1`` at a boundary vertex).
    Returns ``(child, boundary)``.
    """
    nh = t.n_halfedges
    nxt, prv, twin = t.he_next, t.he_prev, t.he_twin
    boundary = np.flatnonzero(twin < 0)
    nb = len(boundary)
    b_index = np.full(nh, -1, dtype=INDEX)
    b_index[boundary] = np.arange(nb, dtype=INDEX)
    B0 = nh + 2 * b_index            # valid where b_index >= 0
    B1 = B0 + 1
    # F-faces
    f_idx = np.arange(nh, dtype=INDEX)
    # E-faces: interior (next a, a, next b, b); boundary (next a, a, B0(a), B1(a))
    a = t.edge_he[:, 0]
    b = t.edge_he[:, 1]
    inner = b >= 0
    bb = np.maximum(b, 0)
    e_idx = np.stack([nxt[a], a, np.where(inner, nxt[bb], B0[a]), np.where(inner, bb, B1[a])], 1)
    # V-faces: ring corners ccw; at a boundary vertex B0(s), corners..., B1(prev(last))
    r_off, r_he = t.vertex_rings()
    counts = np.diff(r_off)
    is_bd = t.boundary_vertex_mask
    extra = np.where(is_bd, 2, 0)
    v_sizes = counts + extra
    v_off = np.zeros(t.n_vertices + 1, dtype=INDEX)
    np.cumsum(v_sizes, out=v_off[1:])
    v_idx = np.empty(v_off[-1], dtype=INDEX)
    shift = np.repeat(np.where(is_bd, 1, 0), counts)
    ring_vertex = np.repeat(np.arange(t.n_vertices, dtype=INDEX), counts)
    pos_in_ring = np.arange(len(r_he), dtype=INDEX) - r_off[ring_vertex]
    v_idx[v_off[ring_vertex] + shift + pos_in_ring] = r_he
    bdv = np.flatnonzero(is_bd)
    first = r_he[r_off[bdv]]
    last = r_he[r_off[bdv + 1] - 1]
    v_idx[v_off[bdv]] = B0[first]
    v_idx[v_off[bdv + 1] - 1] = B1[prv[last]]
    sizes = np.concatenate([t.face_sizes, np.full(t.n_edges, 4, dtype=INDEX), v_sizes])
    offsets = np.zeros(len(sizes) + 1, dtype=INDEX)
    np.cumsum(sizes, out=offsets[1:])
    indices = np.concatenate([f_idx, e_idx.ravel(), v_idx])
    ne = t.n_edges
    ring_pos = t.he_ring_position
    v_start = nh + 4 * ne + v_off                   # first V-face half-edge of each vertex
    bdi = np.flatnonzero(is_bd)
    va, wa = t.face_indices[a], t.he_tip[a]

    def twins_and_edges():          # captures arrays only, so the parent level can be freed
        # the twin of every E-face half-edge; F- and V-face half-edges are their partners
        ep = np.empty((ne, 4), dtype=INDEX)
        ep[:, 0] = a                                                    # c(next a) -> c(a)
        ep[:, 2] = np.where(inner, bb, -1)                              # c(next b) -> c(b)
        nb_ = nxt[bb]
        ep[:, 1] = np.where(inner, v_start[va] + is_bd[va] + ring_pos[nb_], v_start[va])
        na = nxt[a]
        ep[:, 3] = v_start[wa] + is_bd[wa] + ring_pos[na]
        e_he = nh + np.arange(4 * ne, dtype=INDEX)
        ctwin = np.full(len(indices), -1, dtype=INDEX)
        flat = ep.ravel()
        ok = flat >= 0
        ctwin[e_he[ok]] = flat[ok]
        ctwin[flat[ok]] = e_he[ok]
        closing = v_start[bdi + 1] - 1                  # B1(p) -> B0(s) of each boundary vertex
        first = np.concatenate([e_he, closing])
        edge_he = np.stack([first, ctwin[first]], axis=1)
        return ctwin, edge_he

    child = Topology(nh + 2 * nb, offsets, indices, None, None, n_edges=4 * ne + len(bdi),
                     lazy=twins_and_edges)
    he_edge, face_indices = t.he_edge, t.face_indices
    edge_first = np.ascontiguousarray(t.edge_he[:, 0])

    def rings():
        # corner h: [F-face h, E-face of edge(prev h), V-face of its vertex, E-face of edge(h)];
        # B0(s): [E-face B0 -> B1, V-face B0 -> c(s)]; B1(s): [V-face closing, E-face B1 -> ...]
        offsets = np.empty(nh + 2 * nb + 1, dtype=INDEX)
        corners = np.empty(len(indices), dtype=INDEX)
        _dual_rings_kernel(he_edge, prv, edge_first, face_indices, v_start, is_bd, ring_pos,
                           boundary, nxt, offsets, corners)
        return offsets, corners, None    # he_ring_position from the rings when asked

    child._ring_builder = rings
    # boundary points by arithmetic (B0, B1 of each boundary half-edge), so the limit of a
    # last level needs no twins
    child._cache["bd_vertices"] = np.concatenate([np.zeros(nh, dtype=bool),
                                                  np.ones(2 * nb, dtype=bool)])
    return child, boundary


@njit
def _dual_rings_kernel(he_edge, prv, edge_first, face_indices, v_start, is_bd, ring_pos,
                       boundary, nxt, offsets, corners):
    """Counter-clockwise corner rings of a Doo-Sabin level from its parent (see
    :func:`refine_dual`): four per old corner, two per boundary point."""
    nh = len(he_edge)
    for h in range(nh):
        e, p = he_edge[h], prv[h]
        ep = he_edge[p]
        v = face_indices[h]
        k = 4 * h
        offsets[h] = k
        corners[k] = h
        corners[k + 1] = nh + 4 * ep + (0 if edge_first[ep] == p else 2)
        corners[k + 2] = v_start[v] + (1 if is_bd[v] else 0) + ring_pos[h]
        corners[k + 3] = nh + 4 * e + (1 if edge_first[e] == h else 3)
    k = 4 * nh
    for q in range(len(boundary)):
        b = boundary[q]
        es = he_edge[b]
        vb, wb = face_indices[b], face_indices[nxt[b]]
        r = nh + 2 * q
        offsets[r] = k
        corners[k] = nh + 4 * es + 2
        corners[k + 1] = v_start[vb]
        offsets[r + 1] = k + 2
        corners[k + 2] = v_start[wb + 1] - 1
        corners[k + 3] = nh + 4 * es + 3
        k += 4
    offsets[nh + 2 * len(boundary)] = k


def _primal_child_rings(r_off, r_he, quad, nxt, edge_he, face_sizes, child):
    """Counter-clockwise corner rings of a quad-split level from its parent's, by arithmetic.

    Old vertex v: ``4h`` for its old corners h, same order. Edge point of an interior edge
    ``a | b``: ``4a+1, 4 next(b)+3, 4b+1, 4 next(a)+3``; of a boundary edge
    ``4 next(a)+3, 4a+1`` (starting on the boundary). Face point: ``4h+2`` in face order.
    """
    offsets = np.empty(child.n_vertices + 1, dtype=INDEX)
    corners = np.empty(child.n_halfedges, dtype=INDEX)
    _primal_rings_kernel(r_off, r_he, quad, nxt, edge_he, face_sizes, offsets, corners)
    return offsets, corners, None        # he_ring_position from the rings when asked


@njit
def _primal_rings_kernel(r_off, r_he, quad, nxt, edge_he, face_sizes, offsets, corners):
    k = 0
    row = 0
    for v in range(len(r_off) - 1):
        offsets[row] = k
        for i in range(r_off[v + 1] - r_off[v]):
            c = 4 * r_he[r_off[v] + i]
            corners[k] = c
            k += 1
        row += 1
    for e in range(len(edge_he)):
        offsets[row] = k
        a, b = edge_he[e, 0], edge_he[e, 1]
        na = ((a & ~3) | ((a + 1) & 3)) if quad else nxt[a]
        if b >= 0:
            nb = ((b & ~3) | ((b + 1) & 3)) if quad else nxt[b]
            ring = (4 * a + 1, 4 * nb + 3, 4 * b + 1, 4 * na + 3)
            for i in range(4):
                corners[k] = ring[i]
                k += 1
        else:
            c0, c1 = 4 * na + 3, 4 * a + 1
            corners[k] = c0
            corners[k + 1] = c1
            k += 2
        row += 1
    h = 0
    for f in range(len(face_sizes)):
        offsets[row] = k
        for i in range(face_sizes[f]):
            c = 4 * h + 2
            corners[k] = c
            k += 1
            h += 1
        row += 1
    offsets[row] = k
