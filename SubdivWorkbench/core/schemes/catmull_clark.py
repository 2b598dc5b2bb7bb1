"""Catmull-Clark (thesis 3.2.2, eqs. 3.9-3.12; SPEC §2) with creases, darts, corners, semi-sharp.

Refined points are ``[vertex points (n_v); edge points (n_e); face points (n_f)]`` over the
columns ``[P; F]`` (``F`` the face points, see :mod:`..stencils`); the topology is
:func:`..topology.refine_primal`.
"""

import numpy as np
import scipy.sparse as sp

from .._jit import njit
from ..cage import Cage
from ..stencils import Step, _unit_cross, rows_matrix
from ..topology import refine_primal
from . import register
from ._sharp import (CORNER, CREASE, SMOOTH, LevelSharpness, classify, effective_edge_sharpness,
                     effective_holes, effective_vertex_sharpness)
from ._rings import RingRows
from .base import Subdivider


def _or_none(values):
    """None for an all-default (zero / False) attribute array: the child makes it when asked."""
    return values if values.any() else None


def face_point_matrix(t):
    """F = centroid of each face (eq. 3.9): (n_f x n_v)."""
    return rows_matrix(t.face_offsets, t.face_indices, 1.0 / t.face_sizes[t.he_face], t.n_vertices)


def plain(cage):
    """Whether a level has nothing sharp but its boundary edges: no sharpness set, no corners
    added by ``edge-and-corner`` (then every rule follows from valence and boundary alone and
    :func:`_level_rows` needs no per-edge or per-vertex arrays)."""
    if _set(cage._edge_sharpness) or _set(cage._vertex_sharpness):
        return False
    t = cage.topology
    return not (cage.boundary == "edge-and-corner" and t.boundary_vertex_mask.any()
                and (t.boundary_vertex_mask & (t.vertex_face_count == 1)).any())


def _holes(cage):
    """Child face holes (None: none), without the per-face arrays when there cannot be any."""
    if cage._face_holes is None and not (cage.boundary == "none"
                                         and cage.topology.boundary_vertex_mask.any()):
        return None
    holes = effective_holes(cage)
    return _or_none(holes[cage.topology.he_face]) if holes.any() else None


class _Rules:
    """What :func:`_level_rows` reads of a level: the topology arrays and, unless the level is
    :func:`plain`, its sharpness (:class:`LevelSharpness`)."""

    def __init__(self, cage):
        t = cage.topology
        self.t = t
        self.plain = plain(cage)
        self.sh = None if self.plain else LevelSharpness(cage)

    def args(self):
        t, sh = self.t, self.sh
        r_off, r_he = t.vertex_rings()
        quad = t.is_quad
        none_i, none_f, none_b = _NO_INT, np.zeros(0), np.zeros(0, dtype=bool)
        if sh is None:
            rp = rc = none_i
            w = ew = none_f
            he_edge, ev, sharp, sharp_c = none_i, _NO_PAIRS, none_b, _NO_BPAIRS
        else:
            rp = np.asarray(sh.rule_parent, dtype=np.int64)
            rc = np.asarray(sh.rule_child, dtype=np.int64)
            w = np.asarray(sh.weight, dtype=float)
            ew = np.asarray(sh.edge_weight, dtype=float)
            he_edge, ev = t.he_edge, t.edge_vertices
            sharp, sharp_c = sh.edge > 0, sh.edge_child > 0
        return (r_off, r_he, quad, t.face_offsets, t.face_indices,
                none_i if quad else t.he_tip, none_i if quad else t.he_prev,
                none_i if quad else t.he_face, t.boundary_vertex_mask, t.edge_he,
                self.plain, rp, rc, w, he_edge, ev, sharp, sharp_c, ew,
                t.n_vertices, t.n_edges, t.n_faces)


_NO_INT = np.zeros(0, dtype=np.int64)
_NO_PAIRS = np.zeros((0, 2), dtype=np.int64)
_NO_BPAIRS = np.zeros((0, 2), dtype=bool)


def level_matrix(t, sh=None, rules=None):
    """The level's ``B`` on the columns ``[P; F]`` (SPEC §2, §6), rows
    ``[vertex points; edge points; face points]``, filled by :func:`_level_rows` (its docstring
    has the rules). ``rules``: a :class:`_Rules` of the level (else made from ``sh``'s cage)."""
    if rules is None:
        rules = _Rules(sh.cage)
    nv, ne, nf = t.n_vertices, t.n_edges, t.n_faces
    r_off = t.vertex_rings()[0]
    nnz = int(r_off[-1]) * 2 + nv + int(t.boundary_vertex_mask.sum()) + 4 * ne + nf
    I = np.int32 if nnz < 2 ** 31 - 1 else np.int64
    indptr = np.empty(nv + ne + nf + 1, dtype=I)
    indices = np.empty(nnz, dtype=I)
    data = np.empty(nnz)
    _level_rows(*rules.args(), False, _NO_POINTS, _NO_POINTS, indptr, indices, data)
    B = sp.csr_matrix((data, indices, indptr), shape=(nv + ne + nf, nv + nf))
    if (data == 0).any():
        B.eliminate_zeros()
    return B


def level_points(rules, points):
    """The child points of one level, ``B @ [P; A @ P]`` without building ``B`` or ``A``: the
    same kernel as :func:`level_matrix`, applying each row as it is made (the same sums in the
    same order as the matrices' product)."""
    t = rules.t
    p = np.ascontiguousarray(points, dtype=float)
    out = np.empty((t.n_vertices + t.n_edges + t.n_faces, 3))
    nmax = int(np.diff(t.vertex_rings()[0]).max(initial=0)) + 1
    size = max(2 * nmax + 1, 4)
    _level_rows(*rules.args(), True, p, out, _NO_INT, np.empty(size, dtype=np.int64),
                np.empty(size))
    return out


@njit
def _level_rows(r_off, r_he, quad, fo, face_indices, he_tip, he_prev, he_face, bd, edge_he,
                plain, rule_p, rule_c, weight, he_edge, ev, sharp, sharp_child, ew, nv, ne, nf,
                apply, x, out, indptr, indices, data):
    """Rows of one Catmull-Clark level on the columns ``[P; F]``: written as CSR (``indptr,
    indices, data``), or with ``apply`` summed at once over the points ``x`` into ``out`` (the
    face points first, into the last ``n_f`` rows of ``out``, which the other rows then read;
    ``indices, data`` are one row's scratch).

    Vertex rows (eqs. 3.11-3.12 and the sharp rules) ``[V, spokes, faces]`` (the
    :class:`RingRows` layout); the parent and child rules blended by the weight ``w`` (SPEC §6):
    smooth ``(n-2)/n V + 1/n^2 sum(neighbours) + 1/n^2 sum(F)``; crease ``3/4 V + 1/8 (P_a +
    P_b)`` over the sharp spokes (those of the parent for the parent's rule, of the child for the
    child's); corner ``V``. A :func:`plain` level: smooth inside, crease on the boundary along
    its two boundary spokes. Edge rows (eq. 3.10) ``[P_i, P_j, F_L, F_R]``: smooth
    ``(P_i + P_j + F_L + F_R)/4``, sharp the midpoint, semi-sharp ``w * midpoint + (1 - w) *
    smooth`` with ``w`` the midpoint's weight (``LevelSharpness.edge_weight``; a plain level:
    1 on the boundary, else 0). Face rows: ``F`` (eq. 3.9, the centroid).
    """
    if apply:                        # face points: the centroid, as face_point_matrix
        for f in range(nf):
            a, b = fo[f], fo[f + 1]
            w = 1.0 / (b - a)
            a0 = a1 = a2 = 0.0
            for q in range(a, b):
                j = np.uintp(face_indices[q])
                a0 += w * x[j, 0]
                a1 += w * x[j, 1]
                a2 += w * x[j, 2]
            r = nv + ne + f
            out[r, 0] = a0
            out[r, 1] = a1
            out[r, 2] = a2
    k = 0
    for v in range(nv):
        if not apply:
            indptr[v] = k
        a, b = r_off[v], r_off[v + 1]
        m = b - a
        isb = 1 if bd[v] else 0
        if plain:
            rp = CREASE if isb else SMOOTH
            rc = rp
            wv = 1.0
        else:
            rp, rc, wv = rule_p[v], rule_c[v], weight[v]
        c_smooth = (wv if rp == SMOOTH else 0.0) + ((1.0 - wv) if rc == SMOOTH else 0.0)
        c_crease = (wv if rp == CREASE else 0.0) + ((1.0 - wv) if rc == CREASE else 0.0)
        c_corner = (wv if rp == CORNER else 0.0) + ((1.0 - wv) if rc == CORNER else 0.0)
        n = max(float(m + isb), 1.0)
        inv2 = c_smooth / n ** 2
        crease_p = 0.125 * wv if rp == CREASE else 0.0
        crease_c = 0.125 * (1.0 - wv) if rc == CREASE else 0.0
        k0 = k
        indices[k] = v
        data[k] = c_smooth * (m + isb - 2.0) / n + 0.75 * c_crease + c_corner
        s = k + 1                    # spokes
        f = s + m + isb              # faces
        for i in range(m):
            h = r_he[a + i]
            if quad:
                indices[s + i] = face_indices[(h & ~3) | ((h + 1) & 3)]
                indices[f + i] = nv + (h >> 2)
            else:
                indices[s + i] = he_tip[h]
                indices[f + i] = nv + he_face[h]
            data[s + i] = inv2
            data[f + i] = inv2
        incoming = -1
        if isb:
            h = r_he[b - 1]
            incoming = ((h & ~3) | ((h + 3) & 3)) if quad else he_prev[h]
            indices[s + m] = face_indices[incoming]
            data[s + m] = inv2
        if crease_p > 0 or crease_c > 0:
            for i in range(m + isb):
                if plain:            # the boundary spokes, the first and the incoming one
                    if i == 0 or i == m:
                        data[s + i] += crease_p
                    continue
                h = r_he[a + i] if i < m else incoming
                e = he_edge[h]
                end = 1 if ev[e, 0] != v else 0
                if sharp[e]:
                    data[s + i] += crease_p
                if sharp_child[e, end]:
                    data[s + i] += crease_c
        k = f + m
        if apply:
            _emit(indices, data, k0, k, x, out, v, nv, ne)
            k = 0
    for e in range(ne):
        if not apply:
            indptr[nv + e] = k
        ha, hb = edge_he[e, 0], edge_he[e, 1]
        inner = hb >= 0
        w = (0.0 if plain else ew[e]) if inner else 1.0
        vw = 0.5 * w + 0.25 * (1.0 - w)
        fw = 0.25 * (1.0 - w)
        if quad:
            fa, fb = ha >> 2, hb >> 2
            tip = face_indices[(ha & ~3) | ((ha + 1) & 3)]
        else:
            fa, fb = he_face[ha], (he_face[hb] if inner else 0)
            tip = he_tip[ha]
        indices[k] = face_indices[ha]
        indices[k + 1] = tip
        indices[k + 2] = nv + fa
        indices[k + 3] = nv + (fb if inner else fa)
        data[k] = vw
        data[k + 1] = vw
        data[k + 2] = fw
        data[k + 3] = fw
        if apply:
            _emit(indices, data, k, k + 4, x, out, nv + e, nv, ne)
        else:
            k += 4
    if not apply:
        for i in range(nf):
            indptr[nv + ne + i] = k
            indices[k] = nv + i
            data[k] = 1.0
            k += 1
        indptr[nv + ne + nf] = k


@njit
def _emit(indices, data, k0, k1, x, out, row, nv, ne):
    """``out[row] = sum data[k] * [x; F][indices[k]]`` with the face points ``F`` in the last
    rows of ``out`` (column ``nv + f`` is row ``nv + ne + f``)."""
    a0 = a1 = a2 = 0.0
    for k in range(k0, k1):
        j = indices[k]
        w = data[k]
        if j < nv:
            q = np.uintp(j)
            a0 += w * x[q, 0]
            a1 += w * x[q, 1]
            a2 += w * x[q, 2]
        else:
            q = np.uintp(j + ne)
            a0 += w * out[q, 0]
            a1 += w * out[q, 1]
            a2 += w * out[q, 2]
    out[row, 0] = a0
    out[row, 1] = a1
    out[row, 2] = a2


@register
class CatmullClark(Subdivider):
    """Catmull-Clark subdivision of any polygon cage.

    Boundary edges are infinitely sharp (``edge-only``); ``edge-and-corner`` also pins boundary
    vertices with one face. ``none`` refines like ``edge-only`` and marks the faces at the
    boundary as holes of the output (OpenSubdiv).
    """

    name = "catmull-clark"

    def grow(self, v, e, f, h, b):
        return v + e + f, 2 * e + h, h, 4 * h, 2 * b

    def step(self, cage):
        t = cage.topology
        rules = _Rules(cage)           # OpenSubdiv rules, weights, decay, holes (SPEC §6)
        B = level_matrix(t, rules=rules)
        A = face_point_matrix(t)
        return Step(B, A), self._child(cage, rules)

    def advance(self, cage, points):
        """One level applied straight to the points (:func:`level_points`, no matrices)."""
        rules = _Rules(cage)
        new = level_points(rules, points)
        return new, self._child(cage, rules)

    def _child(self, cage, rules):
        t = rules.t
        child_topo = refine_primal(t)
        edge_s = vert_s = None
        sh = rules.sh
        if sh is not None:
            nv, ne = t.n_vertices, t.n_edges
            cs = sh.child_edge_values()
            if cs.any():
                edge_s = np.zeros(child_topo.n_edges)
                edge_s[0:2 * ne:2] = cs[:, 0]
                edge_s[1:2 * ne:2] = cs[:, 1]
                edge_s = _or_none(edge_s)
            cv = sh.child_vertex_values()
            if cv.any():
                vert_s = np.zeros(child_topo.n_vertices)
                vert_s[:nv] = cv
            holes = sh.holes
            holes = _or_none(holes[t.he_face]) if holes.any() else None
        else:
            holes = _holes(cage)
        return Cage.from_topology(
            None, child_topo, edge_sharpness=edge_s, vertex_sharpness=vert_s,
            boundary=cage.boundary, crease_method=cage.crease_method,
            default_knot=cage.default_knot, face_holes=holes)

    def limit_masks(self, cage):
        op = self.limit_operator(cage)
        return op.matrices() if isinstance(op, QuadLimit) else op

    def limit_operator(self, cage):
        """The limit masks of ``cage`` as a :class:`QuadLimit` (applied without building the
        matrices; n-gon cages go through one step, and get plain matrices)."""
        t = cage.topology
        if not t.is_quad:
            # the limit of a vertex is that of its child: go through one step
            step, child = self.step(cage)
            m = step.matrix()
            return tuple((x[:cage.n_vertices] @ m).tocsr() for x in self.limit_masks(child))
        if not (_set(cage._edge_sharpness) or _set(cage._vertex_sharpness)
                or t.boundary_vertex_mask.any()):
            return QuadLimit(cage, None, None)  # closed, nothing sharp: no edge arrays needed
        s_edge = effective_edge_sharpness(cage)
        return QuadLimit(cage, classify(cage, s_edge, effective_vertex_sharpness(cage)), s_edge)


def _set(values):
    return values is not None and bool(np.any(values))


class QuadLimit:
    """Limit positions and tangents on an all-quad mesh (SPEC §2).

    Smooth: ``(n^2 V + 4 sum e_k + sum f_k) / (n (n + 5))`` and the tangents
    ``sum A_n cos(2 pi k/n) e_k + (cos(2 pi k/n) + cos(2 pi (k+1)/n)) f_k`` (and shifted by one
    spoke). These weights depend only on the valence and the slot: they are read from small
    tables (:func:`smooth_limit_tables`) and applied to points straight from the rings
    (:func:`_smooth_limit_apply`, or from the parent level's rings and edges on a closed smooth
    level, :func:`_smooth_limit_from_parent`), or written by :func:`_smooth_limit_rows` over
    the columns of :func:`_limit_columns` (``[V, spokes, opposite corners]`` as
    :class:`RingRows`) when the matrices are asked for. The few
    feature vertices (darts, creases, boundaries, corners) get their rows from
    :func:`feature_masks`, kept as small CSR matrices (``rows``: their vertices).
    :meth:`matrices` gives the three masks as CSR matrices on one index array. ``rule`` None: a
    closed mesh with nothing sharp.
    """

    def __init__(self, cage, rule, s_edge):
        t = cage.topology
        nv = t.n_vertices
        self.n_rows = nv
        self._t = t
        self._ring_args = None
        # a closed, smooth level split from quads: its rows from the parent's rings and edges
        # (refine_primal's _split_parent), without this level's rings
        self._parent = getattr(t, "_split_parent", None) if rule is None else None
        if self._parent is not None:
            self.nmax = max(int(np.diff(self._parent[0]).max(initial=0)), 4)
        else:
            r_off = self._ring[0]
            self.nmax = int((np.diff(r_off) + self._ring[3]).max()) if nv else 1
        self.tables = smooth_limit_tables(self.nmax)
        self._layout = None                 # the full rows' (start, idx), for matrices()
        self.rows = np.zeros(0, dtype=np.int64)
        self.special = None
        if rule is None:
            return
        bd = t.boundary_vertex_mask
        sharp = s_edge > 0
        if (sharp & ~t.boundary_edge_mask).any():
            n_sharp = np.bincount(t.edge_vertices.ravel(),
                                  weights=np.repeat(sharp, 2).astype(float), minlength=nv)
        else:
            n_sharp = 2.0 * bd
        dart = (rule == SMOOTH) & (n_sharp == 1)
        if not ((rule != SMOOTH) | dart).any():
            return
        rr = RingRows(t)
        diag = t.face_indices[t.he_next[t.he_next[rr.corner]]]
        special, sel, csel, parts = feature_masks(t, rr, rule, sharp, dart, diag)
        rows = np.flatnonzero(special)
        start, idx = self._columns(rows)
        vals = self._weights(start, idx)
        # full-layout slot -> slot in the compact rows of the feature vertices
        q = np.full(nv, -1, dtype=np.int64)
        q[rows] = np.arange(len(rows))
        shift = start[:-1].astype(np.int64) - rr.start[rows]
        mats = []
        for which in range(3):
            val = vals[which]
            v, s_sel, c_sel = rows, sel, csel
            part = parts[which]
            if which:                       # darts keep the smooth tangents
                keep = ~dart
                v = rows[keep[rows]]
                s_sel = sel[keep[rr.spoke_owner[sel]]]
                c_sel = csel[keep[rr.corner_owner[csel]]]
                part = [part[0], part[1][keep[rr.spoke_owner[sel]]],
                        part[2][keep[rr.corner_owner[csel]]]]
            val[start[q[v]]] = part[0][v]
            so, co = rr.spoke_owner[s_sel], rr.corner_owner[c_sel]
            val[rr.spoke_slot[s_sel] + shift[q[so]]] = part[1]
            val[rr.face_slot[c_sel] + shift[q[co]]] = part[2]
            mats.append(sp.csr_matrix((val, idx, start), shape=(len(rows), nv)))
        self.rows = rows
        self.special = tuple(mats)

    @property
    def _ring(self):
        """``(r_off, r_he, face_indices, boundary mask)`` of this level (rings made when
        first asked)."""
        if self._ring_args is None:
            t = self._t
            r_off, r_he = t.vertex_rings()
            self._ring_args = (r_off, r_he, t.face_indices, t.boundary_vertex_mask)
        return self._ring_args

    @property
    def _r_off(self):
        return self._ring[0]

    @property
    def _bd(self):
        return self._ring[3]

    def _columns(self, verts):
        """CSR layout ``(start, idx)`` of the rows of ``verts``."""
        r_off, bd = self._r_off, self._bd
        sizes = 1 + 2 * np.diff(r_off)[verts] + bd[verts]
        nnz = int(sizes.sum())
        I = np.int32 if nnz < 2 ** 31 - 1 else np.int64
        start = np.empty(len(verts) + 1, dtype=I)
        idx = np.empty(nnz, dtype=I)
        _limit_columns(*self._ring, verts, start, idx)
        return start, idx

    def _weights(self, start, idx):
        vals = tuple(np.empty(len(idx)) for _ in range(3))  # scipy copies views
        _smooth_limit_rows(start, idx, self._r_off, self._bd, self.nmax, *self.tables, vals)
        return vals

    def matrices(self):
        """``(L, T1, T2)``: CSR matrices (rows: these vertices, columns: the same)."""
        nv = self.n_rows
        if self._layout is None:
            self._layout = self._columns(np.arange(nv))
        start, idx = self._layout
        vals = self._weights(start, idx)
        if self.special is not None:
            for which, m in enumerate(self.special):
                vals[which][_row_slots(start, self.rows)] = m.data
        return tuple(sp.csr_matrix((vals[w], idx, start), shape=(nv, nv)) for w in range(3))

    def apply(self, points, normals=True):
        """``(limit positions, unit normals)`` of these points in one pass (the smooth rows from
        the tables, the feature rows from their matrices); normals None without ``normals``."""
        from ..stencils import csr_apply, limit_apply
        p = np.ascontiguousarray(points, dtype=float)
        n = self.n_rows
        pos = np.empty((n, 3))
        nrm = np.empty((n, 3)) if normals else _NO_POINTS
        if self._parent is not None:
            _smooth_limit_from_parent(*self._parent, self.nmax, *self.tables, normals, p, pos,
                                      nrm)
        else:
            _smooth_limit_apply(*self._ring, self.nmax, *self.tables, normals, p, pos, nrm)
        if self.special is not None:
            if normals:
                pos[self.rows], nrm[self.rows] = limit_apply(*self.special, p)
            else:
                pos[self.rows] = csr_apply(self.special[0], p)
        return pos, (nrm if normals else None)


_NO_POINTS = np.zeros((0, 3))


def _row_slots(start, rows):
    """Slots of rows ``rows`` of a CSR layout with row offsets ``start``, in order."""
    lo, hi = start[rows].astype(np.int64), start[rows + 1].astype(np.int64)
    size = hi - lo
    first = np.repeat(lo - np.concatenate([[0], np.cumsum(size)[:-1]]), size)
    return first + np.arange(int(size.sum()))


@njit
def _limit_column(o, v, a, m, n, r_he, face_indices):
    """Column of slot ``o`` of vertex ``v``'s limit row: ``[V, spokes, the corner opposite V in
    each quad]`` (the :class:`RingRows` layout; a boundary's last spoke is the incoming edge);
    ``a, m``: its ring's start and length, ``n = m + boundary``."""
    if o == 0:
        return v
    if o <= m:
        h = r_he[a + o - 1]
        return face_indices[(h & ~3) | ((h + 1) & 3)]   # quads: next and previous by arithmetic
    if o <= n:
        h = r_he[a + m - 1]
        return face_indices[(h & ~3) | ((h + 3) & 3)]
    h = r_he[a + o - n - 1]
    return face_indices[(h & ~3) | ((h + 2) & 3)]


@njit
def _limit_columns(r_off, r_he, face_indices, bd, verts, start, idx):
    """Columns of the limit rows of ``verts`` (:func:`_limit_column`), as CSR ``start, idx``."""
    k = 0
    for q in range(len(verts)):
        v = verts[q]
        a, b = r_off[v], r_off[v + 1]
        m = b - a
        n = m + (1 if bd[v] else 0)
        start[q] = k
        for o in range(1 + n + m):
            idx[k + o] = _limit_column(o, v, a, m, n, r_he, face_indices)
        k += 1 + n + m
    start[len(verts)] = k


@njit
def _smooth_limit_apply(r_off, r_he, face_indices, bd, nmax, L, T1, T2, normals, x, pos, nrm):
    """The smooth limit rows of every vertex (:func:`_smooth_limit_rows`' weights over
    :func:`_limit_column`'s columns) applied to the points ``x`` without writing the rows, quad
    by quad around each vertex (spoke ``i`` and corner ``i`` from one read of the quad, then a
    boundary's incoming spoke; the matrices' sums in another order): limit positions ``pos``
    and (``normals``) unit normals ``nrm``. Indices as ``uintp`` (no negative-index checks)."""
    K = nmax + 1
    W = 2 * K + 1
    for v in range(len(r_off) - 1):
        a = r_off[v]
        m = r_off[v + 1] - a
        n = m + (1 if bd[v] else 0)
        base = np.uintp(n * W)
        j = np.uintp(v)
        w0, w1, w2 = L[base], T1[base], T2[base]
        x0, x1, x2 = x[j, 0], x[j, 1], x[j, 2]
        p0, p1, p2 = w0 * x0, w0 * x1, w0 * x2
        u0, u1, u2 = w1 * x0, w1 * x1, w1 * x2
        t0, t1, t2 = w2 * x0, w2 * x1, w2 * x2
        for i in range(m):
            h = r_he[a + i]
            f = h & ~3
            js = np.uintp(face_indices[f | ((h + 1) & 3)])
            jc = np.uintp(face_indices[f | ((h + 2) & 3)])
            es = base + np.uintp(1 + i)
            ec = base + np.uintp(K + 1 + i)
            s0, s1, s2 = x[js, 0], x[js, 1], x[js, 2]
            c0, c1, c2 = x[jc, 0], x[jc, 1], x[jc, 2]
            ws, wc = L[es], L[ec]
            p0 += ws * s0 + wc * c0
            p1 += ws * s1 + wc * c1
            p2 += ws * s2 + wc * c2
            if normals:
                ws, wc = T1[es], T1[ec]
                u0 += ws * s0 + wc * c0
                u1 += ws * s1 + wc * c1
                u2 += ws * s2 + wc * c2
                ws, wc = T2[es], T2[ec]
                t0 += ws * s0 + wc * c0
                t1 += ws * s1 + wc * c1
                t2 += ws * s2 + wc * c2
        if n > m:                        # a boundary's incoming spoke (no corner)
            h = r_he[a + m - 1]
            js = np.uintp(face_indices[(h & ~3) | ((h + 3) & 3)])
            es = base + np.uintp(1 + m)
            s0, s1, s2 = x[js, 0], x[js, 1], x[js, 2]
            ws = L[es]
            p0 += ws * s0
            p1 += ws * s1
            p2 += ws * s2
            if normals:
                ws = T1[es]
                u0 += ws * s0
                u1 += ws * s1
                u2 += ws * s2
                ws = T2[es]
                t0 += ws * s0
                t1 += ws * s1
                t2 += ws * s2
        pos[v, 0] = p0
        pos[v, 1] = p1
        pos[v, 2] = p2
        if normals:
            n0, n1, n2 = _unit_cross(u0, u1, u2, t0, t1, t2)
            nrm[v, 0] = n0
            nrm[v, 1] = n1
            nrm[v, 2] = n2


@njit
def _smooth_limit_from_parent(r_off, r_he, fi, he_edge, edge_he, nv, ne, nf, nmax, L, T1, T2,
                              normals, x, pos, nrm):
    """:func:`_smooth_limit_apply` on a closed level split from a quad level (the parent's
    rings ``r_off, r_he``, face indices, half-edge edges and edges): each row's spokes and
    corners by index arithmetic on the parent, in this level's ring order (see
    ``topology._primal_child_rings``), so this level needs no rings; the same sums in the same
    order. Vertex point of ``v``: spokes the edge points of its ring, corners the face points.
    Edge point of ``a | b``: spokes ``F(a), u, F(b), w``, corners the edge points of ``prev a,
    next b, prev b, next a``. Face point: spokes the edge points of ``prev h``, corners the
    vertex points of ``h``, for its corners ``h``."""
    K = nmax + 1
    W = 2 * K + 1
    sp = np.empty(nmax, dtype=np.int64)
    co = np.empty(nmax, dtype=np.int64)
    for r in range(nv + ne + nf):
        if r < nv:
            a = r_off[r]
            m = r_off[r + 1] - a
            for i in range(m):
                h = r_he[a + i]
                sp[i] = nv + he_edge[h]
                co[i] = nv + ne + (h >> 2)
        elif r < nv + ne:
            e = r - nv
            m = 4
            a, b = edge_he[e, 0], edge_he[e, 1]
            na, pa = (a & ~3) | ((a + 1) & 3), (a & ~3) | ((a + 3) & 3)
            nb, pb = (b & ~3) | ((b + 1) & 3), (b & ~3) | ((b + 3) & 3)
            sp[0], sp[1], sp[2], sp[3] = nv + ne + (a >> 2), fi[nb], nv + ne + (b >> 2), fi[na]
            co[0], co[1] = nv + he_edge[pa], nv + he_edge[nb]
            co[2], co[3] = nv + he_edge[pb], nv + he_edge[na]
        else:
            f = r - nv - ne
            m = 4
            for i in range(4):
                sp[i] = nv + he_edge[4 * f + ((i + 3) & 3)]
                co[i] = fi[4 * f + i]
        base = np.uintp(m * W)
        j = np.uintp(r)
        w0, w1, w2 = L[base], T1[base], T2[base]
        x0, x1, x2 = x[j, 0], x[j, 1], x[j, 2]
        p0, p1, p2 = w0 * x0, w0 * x1, w0 * x2
        u0, u1, u2 = w1 * x0, w1 * x1, w1 * x2
        t0, t1, t2 = w2 * x0, w2 * x1, w2 * x2
        for i in range(m):
            js = np.uintp(sp[i])
            jc = np.uintp(co[i])
            es = base + np.uintp(1 + i)
            ec = base + np.uintp(K + 1 + i)
            s0, s1, s2 = x[js, 0], x[js, 1], x[js, 2]
            c0, c1, c2 = x[jc, 0], x[jc, 1], x[jc, 2]
            ws, wc = L[es], L[ec]
            p0 += ws * s0 + wc * c0
            p1 += ws * s1 + wc * c1
            p2 += ws * s2 + wc * c2
            if normals:
                ws, wc = T1[es], T1[ec]
                u0 += ws * s0 + wc * c0
                u1 += ws * s1 + wc * c1
                u2 += ws * s2 + wc * c2
                ws, wc = T2[es], T2[ec]
                t0 += ws * s0 + wc * c0
                t1 += ws * s1 + wc * c1
                t2 += ws * s2 + wc * c2
        pos[r, 0] = p0
        pos[r, 1] = p1
        pos[r, 2] = p2
        if normals:
            n0, n1, n2 = _unit_cross(u0, u1, u2, t0, t1, t2)
            nrm[r, 0] = n0
            nrm[r, 1] = n1
            nrm[r, 2] = n2


@njit
def _smooth_limit_rows(start, idx, r_off, bd, nmax, L, T1, T2, vals):
    """The smooth limit weights on the rows ``start, idx`` of :func:`_limit_columns`, from
    :func:`smooth_limit_tables` by valence and slot, written into ``vals`` (3, nnz) (applied
    without writing them by :func:`_smooth_limit_apply` and :func:`_smooth_limit_from_parent`,
    slot for slot the same weights)."""
    K = nmax + 1
    W = 2 * K + 1
    for q in range(len(start) - 1):
        k = start[q]
        v = idx[k]                       # a row's first column is its vertex
        m = r_off[v + 1] - r_off[v]
        n = m + (1 if bd[v] else 0)
        base = n * W
        for o in range(1 + n + m):
            e = base + o if o <= n else base + K + o - n
            vals[0][k + o] = L[e]
            vals[1][k + o] = T1[e]
            vals[2][k + o] = T2[e]


def smooth_limit_tables(nmax):
    """Weights of the smooth limit masks L, T1, T2 by ``(valence n, slot)``: flattened tables,
    entry ``n * (2K + 1) + role`` with ``K = nmax + 1``, role 0 for V, ``1 + k`` for spoke k,
    ``1 + K + k`` for corner k (read by :func:`_smooth_limit_rows`)."""
    K = nmax + 1
    n = np.arange(nmax + 1, dtype=float)[:, None]
    k = np.arange(K, dtype=float)[None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        wn = 1.0 / (n * (n + 5.0))
        A = 1.0 + np.cos(2 * np.pi / n) + np.cos(np.pi / n) * np.sqrt(2 * (9 + np.cos(2 * np.pi / n)))
        tables = []
        L = np.concatenate([n * n * wn, np.broadcast_to(4 * wn, (nmax + 1, K)),
                            np.broadcast_to(wn, (nmax + 1, K))], axis=1)
        tables.append(L)
        for shift in (0.0, 1.0):
            c0 = np.cos(2 * np.pi * (k - shift) / n)
            c1 = np.cos(2 * np.pi * (k + 1 - shift) / n)
            tables.append(np.concatenate([np.zeros((nmax + 1, 1)), A * c0, c0 + c1], axis=1))
    return [np.nan_to_num(x).ravel() for x in tables]


def dart_matrix(n):
    """Local subdivision matrix of a dart of valence n (sharp spoke 0) on quads.

    Roles ``[V, e_0 .. e_{n-1}, f_0 .. f_{n-1}]`` (``f_k`` opposite V between spokes k, k+1):
    smooth vertex rule, the sharp spoke's edge point the midpoint, the others smooth."""
    size = 2 * n + 1
    F = np.zeros((n, size))
    for k in range(n):
        F[k, [0, 1 + k, 1 + (k + 1) % n, 1 + n + k]] += 0.25
    M = np.zeros((size, size))
    M[0, 0] = (n - 2.0) / n
    M[0, 1:1 + n] = 1.0 / n ** 2
    M[0] += F.sum(axis=0) / n ** 2
    for k in range(n):
        row = M[1 + k]
        if k == 0:
            row[[0, 1]] = 0.5
        else:
            row[[0, 1 + k]] += 0.25
            row += 0.25 * (F[k - 1] + F[k])
    M[1 + n:] = F
    return M


def dart_limit_weights(n):
    """Limit weights of a dart: the left eigenvector of eigenvalue 1 of :func:`dart_matrix`."""
    w, vl = np.linalg.eig(dart_matrix(n).T)
    left = np.real(vl[:, np.argmin(np.abs(w - 1.0))])
    return left / left.sum()


def feature_masks(t, rr, rule, sharp, dart, diag):
    """Weights of darts, creases, boundaries and corners: ``(special vertex mask, their spokes,
    their corners, [L, T1, T2])``, each ``[self (n_v), spoke weights, corner weights]`` for the
    selected spokes and corners of :class:`RingRows` (None where there are none).

    Dart: the exact limit (:func:`dart_limit_weights`), smooth tangents. Crease / boundary:
    ``2/3 V + 1/6 (P_a + P_b)``; along ``P_a - P_b``; across, on each side of the crease, Biermann
    et al.'s boundary tangent (as OpenSubdiv's limit masks; the uniform B-spline's at regular
    vertices), the two sides subtracted so that their normals add. Corner: ``V``; tangents by a cos/sin fit of the spokes
    (interior) or the two boundary spokes and the mean of the inside (boundary).
    """
    special = (rule != SMOOTH) | dart
    if not special.any():
        return None
    nv = t.n_vertices
    bd = t.boundary_vertex_mask
    so = rr.spoke_owner
    sel = np.flatnonzero(special[so])                      # spokes of feature vertices
    o, p = so[sel], rr.spoke_pos[sel]
    sh = sharp[rr.spoke_edge[sel]] | (bd[o] & ((p == 0) | (p == rr.m[o])))
    csel = np.flatnonzero(special[rr.corner_owner])        # corners of feature vertices
    co, cp = rr.corner_owner[csel], rr.spoke_pos[csel]
    n = rr.n
    L, T1, T2 = ([np.zeros(nv), np.zeros(len(sel)), np.zeros(len(csel))] for _ in range(3))
    _dart_positions(L, dart, o, p, co, cp, sh, n)
    # first and second sharp spoke of each vertex
    first = np.full(nv, -1)
    second = np.full(nv, -1)
    shi = np.flatnonzero(sh)
    first[o[shi[::-1]]] = p[shi[::-1]]
    later = shi[p[shi] > first[o[shi]]]
    second[o[later[::-1]]] = p[later[::-1]]
    crease = rule == CREASE
    ends = sh & crease[o]
    L[0][crease] += 2.0 / 3.0
    L[1][ends] += 1.0 / 6.0
    T1[1][ends & (p == first[o])] += 1.0
    T1[1][ends & (p == second[o])] -= 1.0
    period = np.maximum(n, 1)
    for side in (1, 2):
        j = np.where(bd, rr.m, np.mod(second - first, period))
        span = (j if side == 1 else period - j).astype(float)
        ok = crease & ((side == 1) | ~bd) & (first >= 0) & (second >= 0)
        theta = np.pi / np.maximum(span, 1.0)
        sign = 1.0 if side == 1 else -1.0

        def local(pos, owner):
            rel = np.mod(pos - first[owner], period[owner])
            return (rel if side == 1 else rel - j[owner]).astype(float)

        # Biermann et al.'s cross-boundary tangent for a side of k faces, theta = pi / k
        # (the uniform B-spline's at k = 2; one face: 3 (P_a + P_b) - 6 V)
        k = span
        with np.errstate(divide="ignore", invalid="ignore"):
            cos_t, sin_t = np.cos(theta), np.sin(theta)
            denom = np.where(k > 1, 1.0 / (k * (3.0 + cos_t)), 0.0)
            R = np.where(k > 1, (cos_t + 1.0) / sin_t, 0.0)
        w_vertex = np.where(k > 1, 4.0 * R * (cos_t - 1.0) * denom, -6.0)
        w_end = np.where(k > 1, -R * (1.0 + 2.0 * cos_t) * denom, 3.0)
        q = local(p, o)
        on_s = ok[o] & (q > 0) & (q < span[o])
        w_s = np.where(on_s, 4.0 * np.sin(q * theta[o]) * denom[o], 0.0)
        qc = local(cp, co)
        on_c = ok[co] & (qc >= 0) & (qc < span[co]) & (span[co] > 1)
        w_c = np.where(on_c, (np.sin(qc * theta[co]) + np.sin((qc + 1) * theta[co])) * denom[co],
                       0.0)
        T2[1] += sign * w_s
        T2[2] += sign * w_c
        e = ends & ok[o]
        T2[1][e] += sign * w_end[o[e]]
        T2[0][ok] += sign * w_vertex[ok]
    corner = rule == CORNER
    L[0][corner] += 1.0
    ci = corner[o] & ~bd[o]
    ang = 2 * np.pi * p / period[o]
    T1[1][ci] += np.cos(ang[ci])
    T2[1][ci] += np.sin(ang[ci])
    cb = corner[o] & bd[o]
    e0 = cb & (p == 0)
    ek = cb & (p == rr.m[o])
    T1[1][e0] += 1.0
    T1[1][ek] -= 1.0
    inside = cb & ~e0 & ~ek
    cin = corner[co] & bd[co]
    cnt = np.maximum(np.bincount(o[inside], minlength=nv) + np.bincount(co[cin], minlength=nv), 1)
    T2[1][inside] += 1.0 / cnt[o[inside]]
    T2[2][cin] += 1.0 / cnt[co[cin]]
    T2[1][e0 | ek] -= 0.5
    return special, sel, csel, (L, T1, T2)


def _dart_positions(L, dart, o, p, co, cp, sharp, n):
    """Exact limit positions at darts (one sharp spoke), grouped by valence."""
    if not dart.any():
        return
    sharp_pos = np.zeros(len(dart), dtype=np.int64)
    ds = sharp & dart[o]
    sharp_pos[o[ds]] = p[ds]
    for val in np.unique(n[dart]):
        w = dart_limit_weights(int(val))
        s = dart[o] & (n[o] == val)
        c = dart[co] & (n[co] == val)
        L[0][dart & (n == val)] += w[0]
        L[1][s] += w[1 + (p[s] - sharp_pos[o[s]]) % val]
        L[2][c] += w[1 + val + (cp[c] - sharp_pos[co[c]]) % val]
