"""Refinement as sparse matrices: one :class:`Step` per level, composed or applied in turn.

Every rule is linear in the cage points (SPEC §8). A level is stored as at most two sparse
stages, so no rule has to expand its face points into the old points:

    X = [P ; A @ P]      (A: the face points, optional)
    P' = B @ X

``Step.matrix()`` gives the single (n_new x n_old) matrix ``B @ [I ; A]``; :class:`Plan` keeps the
steps of all levels and the limit masks and re-applies them to moved cage points.
"""

import numpy as np
import scipy.sparse as sp

from ._jit import njit


def coo(rows, cols, vals, shape):
    """CSR matrix from concatenated triplet lists (duplicates are summed)."""
    if isinstance(rows, list) and not rows:
        return sp.csr_matrix(shape)
    rows = np.concatenate(rows) if isinstance(rows, list) else rows
    cols = np.concatenate(cols) if isinstance(cols, list) else cols
    vals = np.concatenate(vals) if isinstance(vals, list) else vals
    m = sp.csr_matrix((vals, (rows, cols)), shape=shape)
    m.sum_duplicates()
    return m


def rows_matrix(offsets, indices, weights, n_cols):
    """CSR matrix whose row r has ``indices[offsets[r]:offsets[r+1]]`` (no sorting needed)."""
    return sp.csr_matrix((weights, indices, offsets), shape=(len(offsets) - 1, n_cols))


class Step:
    """One level of refinement: ``P' = B @ [P ; A @ P]`` (``A`` may be None)."""

    def __init__(self, B, A=None):
        self.B = B
        self.A = A

    @property
    def n_out(self):
        return self.B.shape[0]

    def apply(self, points):
        """``B @ [P ; A @ P]`` by :func:`csr_apply` (the face points written in place)."""
        points = _as_columns(points)
        if self.A is None:
            return csr_apply(self.B, points)
        n = len(points)
        x = np.empty((n + self.A.shape[0], points.shape[1]))
        x[:n] = points
        csr_apply(self.A, points, out=x[n:])
        return csr_apply(self.B, x)

    def matrix(self):
        if self.A is None:
            return self.B.tocsr()
        n = self.A.shape[1]
        return (self.B @ sp.vstack([sp.identity(n, format="csr"), self.A], format="csr")).tocsr()


class Plan:
    """Everything needed to turn cage points into the output of ``levels`` levels.

    Built once per topology (scheme, levels, sharpness, knots); :meth:`apply` is the fast path for
    edits that only move cage points.
    """

    def __init__(self, steps, result, limit=None, n_in=None):
        self.steps = steps
        self.result = result              # output Cage with points None
        self._limit = limit               # (L, T1, T2), an operator (Subdivider.limit_operator)
        self._limit_matrices = None
        self.n_in = n_in
        self._composed = None

    @property
    def n_out(self):
        return self.result.n_vertices

    @property
    def limit(self):
        """The limit masks ``(L, T1, T2)`` as sparse matrices on the last level, or None."""
        if self._limit is None or not hasattr(self._limit, "matrices"):
            return self._limit
        if self._limit_matrices is None:
            self._limit_matrices = self._limit.matrices()
        return self._limit_matrices

    def refined(self, points):
        """The points of the last level (before any limit projection), level by level."""
        p = _as_columns(points)
        for s in self.steps:
            p = s.apply(p)
        return p

    def positions(self, points):
        """Refined (or limit) points, applied level by level; ``(positions, last level)``. No
        tangents or normals are computed."""
        p = self.refined(points)
        if self._limit is not None:
            return self._apply_limit(p, normals=False)[0], p
        return p, p

    def _apply_limit(self, p, normals=True):
        if hasattr(self._limit, "apply"):
            return self._limit.apply(p, normals=normals)
        if not normals:
            return csr_apply(self._limit[0], p), None
        return limit_apply(*self._limit, p)

    def apply(self, points):
        """(positions, normals or None) for these cage points; with limit masks the positions,
        tangents and normals come from one pass (:func:`limit_apply`)."""
        p = self.refined(points)
        if self._limit is None:
            return p, None
        return self._apply_limit(p)

    def matrix(self):
        """The composed stencil matrix (rows: output points, columns: cage points)."""
        if self._composed is None:
            m = sp.identity(self.n_in, format="csr")
            for s in self.steps:
                m = (s.matrix() @ m).tocsr()
            if self.limit is not None:
                m = (self.limit[0] @ m).tocsr()
            m.sum_duplicates()
            self._composed = m
        return self._composed

    def output(self, points):
        """The output :class:`Cage` for these cage points."""
        pos, normals = self.apply(points)
        _check_output(pos, "points")
        if normals is not None:
            _check_output(normals, "normals")
        out = self.result.with_points(np.ascontiguousarray(pos, dtype=float), check=False)
        out.normals = normals
        return out


def _as_columns(points):
    p = np.asarray(points, dtype=float)
    return np.ascontiguousarray(p if p.ndim == 2 else p.reshape(len(p), -1))


def _csr_parts(m):
    m = m.tocsr() if not sp.isspmatrix_csr(m) else m
    return m.indptr, m.indices, np.asarray(m.data, dtype=float)


def csr_apply(m, x, out=None):
    """``m @ x`` for a sparse matrix and an (n, c) float array, by a compiled kernel (numba):
    the same sums as scipy's ``m @ x`` in the same order, without its per-column overhead."""
    x = _as_columns(x)
    if m.shape[1] != len(x):
        raise ValueError(f"matrix has {m.shape[1]} columns, points {len(x)} rows")
    if out is None:
        out = np.empty((m.shape[0], x.shape[1]))
    indptr, indices, data = _csr_parts(m)
    _csr_apply_kernel(indptr, indices, data, x, out)
    return out


@njit
def _csr_apply_kernel(indptr, indices, data, x, out):
    c = x.shape[1]
    for r in range(len(indptr) - 1):
        if c == 3:
            a0 = 0.0
            a1 = 0.0
            a2 = 0.0
            for k in range(indptr[r], indptr[r + 1]):
                j = np.uintp(indices[k])
                w = data[k]
                a0 += w * x[j, 0]
                a1 += w * x[j, 1]
                a2 += w * x[j, 2]
            out[r, 0] = a0
            out[r, 1] = a1
            out[r, 2] = a2
        else:
            for i in range(c):
                out[r, i] = 0.0
            for k in range(indptr[r], indptr[r + 1]):
                j = np.uintp(indices[k])
                w = data[k]
                for i in range(c):
                    out[r, i] += w * x[j, i]


def limit_apply(L, T1, T2, points):
    """``(L @ P, unit(T1 @ P x T2 @ P))`` in one pass over the rows (3 columns): the limit masks
    of a plan applied without the tangent arrays."""
    p = _as_columns(points)
    if p.shape[1] != 3:
        raise ValueError("limit_apply needs (n, 3) points")
    n = L.shape[0]
    pos = np.empty((n, 3))
    nrm = np.empty((n, 3))
    _limit_kernel(*_csr_parts(L), *_csr_parts(T1), *_csr_parts(T2), p, pos, nrm)
    return pos, nrm


@njit
def _limit_kernel(lp, li, lx, ap, ai, ax, bp, bi, bx, x, pos, nrm):
    for r in range(len(lp) - 1):
        p0 = 0.0
        p1 = 0.0
        p2 = 0.0
        for k in range(lp[r], lp[r + 1]):
            j = np.uintp(li[k])
            w = lx[k]
            p0 += w * x[j, 0]
            p1 += w * x[j, 1]
            p2 += w * x[j, 2]
        u0 = 0.0
        u1 = 0.0
        u2 = 0.0
        for k in range(ap[r], ap[r + 1]):
            j = np.uintp(ai[k])
            w = ax[k]
            u0 += w * x[j, 0]
            u1 += w * x[j, 1]
            u2 += w * x[j, 2]
        v0 = 0.0
        v1 = 0.0
        v2 = 0.0
        for k in range(bp[r], bp[r + 1]):
            j = np.uintp(bi[k])
            w = bx[k]
            v0 += w * x[j, 0]
            v1 += w * x[j, 1]
            v2 += w * x[j, 2]
        n0, n1, n2 = _unit_cross(u0, u1, u2, v0, v1, v2)
        pos[r, 0] = p0
        pos[r, 1] = p1
        pos[r, 2] = p2
        nrm[r, 0] = n0
        nrm[r, 1] = n1
        nrm[r, 2] = n2
def _check_output(values, what):
    if not np.isfinite(values).all():
        from .errors import fail
        rows = np.flatnonzero(~np.isfinite(values).all(axis=1))
        fail(f"the refined {what} are not finite (coordinates or knot intervals too extreme for "
             f"float64) at output points", rows)


def unit_normals(t1, t2):
    """Unit ``t1 x t2`` per row, scale-free (:func:`_unit_cross`); zero where a tangent is
    zero."""
    t1, t2 = _as_columns(t1), _as_columns(t2)
    out = np.empty((len(t1), 3))
    _unit_normals_kernel(t1, t2, out)
    return out


@njit
def _unit_normals_kernel(t1, t2, out):
    for r in range(len(t1)):
        out[r, 0], out[r, 1], out[r, 2] = _unit_cross(t1[r, 0], t1[r, 1], t1[r, 2],
                                                      t2[r, 0], t2[r, 1], t2[r, 2])


@njit
def _unit_cross(u0, u1, u2, v0, v1, v2):
    """Unit ``u x v``, scale-free: each vector is divided by its largest component first (so
    1e300 or 1e-320 coordinates neither overflow nor vanish); zero where one of them is zero.
    Used by every kernel that makes normals. Where both vectors and their product are well
    inside float64's range (the usual case) the product is normalised directly, by one square
    root and one division."""
    bu = max(abs(u0), abs(u1), abs(u2))
    bv = max(abs(v0), abs(v1), abs(v2))
    if not (bu > 0 and bv > 0):
        return 0.0, 0.0, 0.0
    if 1e-60 < bu < 1e60 and 1e-60 < bv < 1e60:
        n0 = u1 * v2 - u2 * v1
        n1 = u2 * v0 - u0 * v2
        n2 = u0 * v1 - u1 * v0
        q = n0 * n0 + n1 * n1 + n2 * n2
        if q > 1e-280:                      # far from underflow: the square root is exact
            r = 1.0 / np.sqrt(q)
            return n0 * r, n1 * r, n2 * r
    u0, u1, u2 = u0 / bu, u1 / bu, u2 / bu
    v0, v1, v2 = v0 / bv, v1 / bv, v2 / bv
    n0 = u1 * v2 - u2 * v1
    n1 = u2 * v0 - u0 * v2
    n2 = u0 * v1 - u1 * v0
    bn = max(abs(n0), abs(n1), abs(n2))
    if not bn > 0:
        return 0.0, 0.0, 0.0
    n0, n1, n2 = n0 / bn, n1 / bn, n2 / bn
    length = np.sqrt(n0 * n0 + n1 * n1 + n2 * n2)
    return n0 / length, n1 / length, n2 / length
