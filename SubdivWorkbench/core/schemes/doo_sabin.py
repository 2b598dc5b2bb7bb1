"""Doo-Sabin (thesis 3.2.1, eqs. 3.1-3.2; SPEC §3), with boundaries.

New point of corner i of an n-gon: ``sum_j alpha_ij P_j``, ``alpha_ii = (n+5)/(4n)``,
``alpha_ij = (3 + 2 cos(2 pi (i-j)/n)) / (4n)``. Topology: :func:`..topology.refine_dual`.

Boundary rule (not in the thesis): each boundary edge ``u -> w`` gets two new boundary points
``3/4 u + 1/4 w`` and ``1/4 u + 3/4 w``, joined to the corners of its face by a boundary E-face and
to the V-face of each end, so the boundary polygon is refined exactly like a Chaikin curve and the
limit boundary is the uniform quadratic B-spline of the cage's boundary polygon.
"""

import numpy as np
import scipy.sparse as sp

from .._jit import njit
from ..cage import Cage
from ..stencils import Step, _unit_cross
from ..topology import refine_dual
from . import register
from .base import Subdivider


def corner_weights(n):
    """(n, n) Doo-Sabin weights ``alpha[i, j]`` of an n-gon (eq. 3.2; 9/16, 3/16, 3/16, 1/16)."""
    d = np.subtract.outer(np.arange(n), np.arange(n))
    a = (3.0 + 2.0 * np.cos(2.0 * np.pi * d / n)) / (4.0 * n)
    a[np.diag_indices(n)] = (n + 5.0) / (4.0 * n)
    return a


def corner_matrix(t, weights_of_size, boundary, n_rows, boundary_weights=None):
    """CSR matrix of the new corner points (rows ``h``: ``sum_j W[i, j] P_j`` over the face of
    corner h, ``W = weights_of_size(n)``, an (n, n) array) and the
    two points of each boundary half-edge (``boundary_weights``: (n_b, 4) ``[B0 at u, B0 at w,
    B1 at w, B1 at u]``, Chaikin's 3/4, 1/4 by default), built straight in row order: the rows
    of a face are contiguous, ``n`` entries each."""
    sizes = t.face_sizes
    nb = len(boundary)
    # weights_of_size(n) of the sizes present, flattened: W[w_off[n] + i * n + j]
    w_off = np.zeros(int(sizes.max()) + 1, dtype=np.int64)
    blocks, at = [], 0
    for n in np.unique(sizes):
        w_off[n] = at
        blocks.append(np.asarray(weights_of_size(int(n)), dtype=float).ravel())
        at += int(n) * int(n)
    W = np.concatenate(blocks)
    nnz = int((sizes.astype(np.int64) ** 2).sum()) + 4 * nb
    I = np.int32 if nnz < 2 ** 31 - 1 else np.int64
    indptr = np.empty(n_rows + 1, dtype=I)
    idx = np.empty(nnz, dtype=np.int32)
    val = np.empty(nnz)
    # per boundary half-edge u -> w: B0 = a u + b w, B1 = c w + d u (Chaikin: 3/4, 1/4)
    bw = np.tile([0.75, 0.25, 0.75, 0.25], (nb, 1)) if boundary_weights is None \
        else np.asarray(boundary_weights, dtype=float).reshape(nb, 4)
    _corner_rows(t.face_offsets, t.face_indices, W, w_off, boundary, t.he_tip, bw, indptr, idx,
                 val)
    return sp.csr_matrix((val, idx, indptr), shape=(n_rows, t.n_vertices))


@njit
def _corner_rows(fo, fi, W, w_off, boundary, he_tip, bw, indptr, idx, val):
    """Rows of :func:`corner_matrix`: face after face, ``n`` entries per corner; then two rows
    of two entries per boundary half-edge."""
    k = 0
    for f in range(len(fo) - 1):
        a, n = fo[f], fo[f + 1] - fo[f]
        for i in range(n):
            indptr[a + i] = k
            for j in range(n):
                idx[k] = fi[a + j]
                val[k] = W[w_off[n] + i * n + j]
                k += 1
    r = fo[len(fo) - 1]
    for q in range(len(boundary)):
        u, w = fi[boundary[q]], he_tip[boundary[q]]
        indptr[r] = k
        idx[k], val[k], idx[k + 1], val[k + 1] = u, bw[q, 0], w, bw[q, 1]
        indptr[r + 1] = k + 2
        idx[k + 2], val[k + 2], idx[k + 3], val[k + 3] = w, bw[q, 2], u, bw[q, 3]
        k += 4
        r += 2
    indptr[r] = k


@register
class DooSabin(Subdivider):
    """Doo-Sabin subdivision of any polygon cage (see the module docstring for boundaries)."""

    name = "doo-sabin"

    def grow(self, v, e, f, h, b):
        return h + 2 * b, (4 * e + 2 * h + 2 * b + 2 * b) // 2, f + e + v, 4 * e + 2 * h + 2 * b, 2 * b

    def step(self, cage):
        t = cage.topology
        child_topo, boundary = refine_dual(t)
        B = corner_matrix(t, corner_weights, boundary, child_topo.n_vertices)
        child = Cage.from_topology(None, child_topo, boundary=cage.boundary,
                                   default_knot=cage.default_knot,
                                   face_holes=self._child_holes(cage, child_topo))
        return Step(B), child

    @staticmethod
    def _child_holes(cage, child_topo):
        if not cage.face_holes.any():
            return None
        holes = np.zeros(child_topo.n_faces, dtype=bool)
        holes[:cage.n_faces] = cage.face_holes
        return holes

    def limit_masks(self, cage):
        return dual_limit_masks(cage, corner_weights)

    def limit_operator(self, cage):
        """The limit masks as a :class:`DualLimit` (applied without building them)."""
        return DualLimit(cage, corner_weights)


def dual_limit_masks(cage, weights_of_size):
    """Limit positions and tangents of Doo-Sabin at the vertices of ``cage``.

    Interior vertex: the centroid of its V-face one level down (every face converges to its
    centroid, SPEC §3), ``Q_r`` its corners in ring order (``Q_r = sum_j alpha_ij P_j`` over face
    r), and that V-face's tangent plane ``sum cos(2 pi r/m) Q_r``, ``sum sin(2 pi r/m) Q_r``.
    Boundary vertex: the quadratic B-spline of the boundary polygon, ``(P_a + 6 V + P_b) / 8``;
    tangents along ``P_b - P_a`` and into the surface towards the mean of its corners ``Q_r``.

    Each row is laid out ``[V, spokes, the other vertices of each corner's face]`` (a spoke
    collects ``alpha_1`` from the two faces beside it), so the three masks are CSR matrices on one
    index array, built without sorting. ``weights_of_size(n)`` must be circulant (depend on
    ``i - j`` only), as Doo-Sabin's is.
    """
    return DualLimit(cage, weights_of_size).matrices()


class DualLimit:
    """The masks of :func:`dual_limit_masks` as an operator: :meth:`apply` sums them over the
    points in one pass without building them (:func:`_dual_limit_rows` in its apply mode),
    :meth:`matrices` builds them (the same kernel writing the rows)."""

    def __init__(self, cage, weights_of_size):
        t = cage.topology
        self.n_rows = t.n_vertices
        r_off, r_he = t.vertex_rings()
        sizes = t.face_sizes
        nmax = int(sizes.max())
        alpha = np.zeros((nmax + 1, nmax + 1))                    # alpha[n, d]
        for n in np.unique(sizes):
            alpha[n, :n] = weights_of_size(int(n))[0]
        # cos, sin (2 pi r / m) by ring size m: entry m * (mmax + 1) + r
        mmax = int(np.diff(r_off).max(initial=1))
        m_ = np.arange(mmax + 1, dtype=float)[:, None]
        with np.errstate(divide="ignore", invalid="ignore"):
            ang = 2.0 * np.pi * np.arange(mmax + 1)[None, :] / m_
            trig = np.nan_to_num(np.stack([np.cos(ang), np.sin(ang)])).reshape(2, -1)
        self._mmax, self._fmax = mmax, nmax
        self._args = (r_off, r_he, t.face_offsets, t.he_face, t.face_indices,
                      t.boundary_vertex_mask, alpha, trig[0], trig[1], mmax + 1)

    def matrices(self):
        """``(L, T1, T2)`` as CSR matrices."""
        nv = self.n_rows
        start = np.empty(nv + 1, dtype=np.int64)
        _dual_limit_rows(*self._args, 0, start, _NO_I, _NO_V, _NO_P, _NO_P, _NO_P)
        nnz = int(start[-1])
        I = np.int32 if nnz < 2 ** 31 - 1 else np.int64
        idx = np.empty(nnz, dtype=I)
        vals = np.empty((3, nnz))
        _dual_limit_rows(*self._args, 1, start, idx, vals, _NO_P, _NO_P, _NO_P)
        start = start.astype(I)
        return tuple(sp.csr_matrix((vals[w].copy(), idx, start), shape=(nv, nv))
                     for w in range(3))

    def apply(self, points, normals=True):
        """``(limit positions, unit normals or None)`` in one pass over the rings."""
        p = np.ascontiguousarray(points, dtype=float)
        pos = np.empty((self.n_rows, 3))
        nrm = np.empty((self.n_rows, 3)) if normals else _NO_P
        size = 2 + self._mmax * (1 + max(self._fmax - 3, 0))      # the longest row
        idx = np.empty(size, dtype=np.int64)
        vals = np.empty((3, size))
        _dual_limit_rows(*self._args, 3 if normals else 2, _NO_I64, idx, vals, p, pos, nrm)
        return pos, (nrm if normals else None)


_NO_I = np.zeros(0, dtype=np.int32)
_NO_I64 = np.zeros(0, dtype=np.int64)
_NO_V = np.zeros((3, 0))
_NO_P = np.zeros((0, 3))


@njit
def _dual_limit_rows(r_off, r_he, fo, he_face, face_indices, bd, alpha, cos_t, sin_t, width,
                     mode, start, idx, vals, x, pos, nrm):
    """Rows of :func:`dual_limit_masks` (its docstring has the rules). ``mode`` 0: the row
    offsets ``start``; 1: the columns ``idx`` and the three masks' weights ``vals`` (3, nnz);
    2: each row made in ``idx, vals`` (one row's scratch) and applied to the points ``x`` at
    once (limit positions ``pos``), 3: also the unit normals ``nrm``. ``cos_t, sin_t``:
    ``cos, sin (2 pi r / m)`` at ``m * width + r``. A corner's spoke, the previous vertex and
    the face's other vertices are read from its face (one place in memory)."""
    k = 0
    for v in range(len(r_off) - 1):
        a, b = r_off[v], r_off[v + 1]
        m = b - a
        isb = bd[v]
        n = m + (1 if isb else 0)
        if mode == 0:
            others = 0
            for r in range(m):
                # (a 2-gon, e.g. the V-face of a valence-2 vertex, has none)
                f = he_face[r_he[a + r]]
                others += max(fo[f + 1] - fo[f] - 3, 0)
            start[v] = k
            k += 1 + n + others
            continue
        k = start[v] if mode == 1 else 0
        for o in range(k, k + 1 + n):
            vals[0, o] = 0.0
            vals[1, o] = 0.0
            vals[2, o] = 0.0
        idx[k] = v
        o = k + 1 + n
        inv_m = 1.0 / m if m else 0.0
        for r in range(m):
            h = r_he[a + r]
            f = he_face[h]
            f0 = fo[f]
            size = fo[f + 1] - f0
            i = h - f0
            jd = i + 1 if i + 1 < size else 0
            idx[k + 1 + r] = face_indices[np.uintp(f0 + jd)]         # spoke r: the tip of h
            if isb and r == m - 1:                                  # the incoming spoke
                jd = i - 1 if i > 0 else size - 1
                idx[k + 1 + m] = face_indices[np.uintp(f0 + jd)]
            if isb:
                c0, c1, c2 = 0.0, 0.0, inv_m           # only the mean of the corners, across
            else:
                q = np.uintp(m * width + r)           # cos, sin (2 pi r / m)
                c0, c1, c2 = inv_m, cos_t[q], sin_t[q]
            nxt = r + 1 if r + 1 < n else 0       # corner r lies between spokes r and r + 1
            arow = alpha[np.uintp(size)]
            a0, a1 = arow[0], arow[1]
            vals[0, k] += c0 * a0
            vals[1, k] += c1 * a0
            vals[2, k] += c2 * a0
            s_ = k + 1 + r
            vals[0, s_] += c0 * a1
            vals[1, s_] += c1 * a1
            vals[2, s_] += c2 * a1
            s_ = k + 1 + nxt
            vals[0, s_] += c0 * a1
            vals[1, s_] += c1 * a1
            vals[2, s_] += c2 * a1
            for d in range(2, size - 1):
                jd = i + d
                if jd >= size:
                    jd -= size
                idx[o] = face_indices[np.uintp(f0 + jd)]
                ad = arow[np.uintp(d)]
                vals[0, o] = c0 * ad
                vals[1, o] = c1 * ad
                vals[2, o] = c2 * ad
                o += 1
        if isb:                                   # (P_a + 6V + P_b)/8, P_b - P_a, inwards
            vals[0, k] += 0.75
            vals[2, k] -= 0.75
            for s_ in (k + 1, k + 1 + m):
                vals[0, s_] += 0.125
                vals[1, s_] += 1.0 if s_ == k + 1 else -1.0
                vals[2, s_] -= 0.125
        if mode == 1:
            k = o
            continue
        p0 = p1 = p2 = u0 = u1 = u2 = t0 = t1 = t2 = 0.0
        for q in range(o):
            j = np.uintp(idx[q])
            x0, x1, x2 = x[j, 0], x[j, 1], x[j, 2]
            w0, w1, w2 = vals[0, q], vals[1, q], vals[2, q]
            p0 += w0 * x0
            p1 += w0 * x1
            p2 += w0 * x2
            u0 += w1 * x0
            u1 += w1 * x1
            u2 += w1 * x2
            t0 += w2 * x0
            t1 += w2 * x1
            t2 += w2 * x2
        pos[v, 0] = p0
        pos[v, 1] = p1
        pos[v, 2] = p2
        if mode == 3:
            n0, n1, n2 = _unit_cross(u0, u1, u2, t0, t1, t2)
            nrm[v, 0] = n0
            nrm[v, 1] = n1
            nrm[v, 2] = n2
    if mode == 0:
        start[len(r_off) - 1] = k


def sp_csr(val, idx, start, n):
    return sp.csr_matrix((val, idx, start.astype(idx.dtype)), shape=(n, n))
