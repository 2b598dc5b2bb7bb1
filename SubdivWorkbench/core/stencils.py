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
        if self.A is None:
            return self.B @ points
        return self.B @ np.concatenate([points, self.A @ points])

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
        self.limit = limit                # (L, T1, T2) sparse matrices or None
        self.n_in = n_in
        self._composed = None

    @property
    def n_out(self):
        return self.result.n_vertices

    def positions(self, points):
        """Refined (or limit) points, applied level by level."""
        p = np.asarray(points, dtype=float)
        for s in self.steps:
            p = s.apply(p)
        if self.limit is not None:
            return self.limit[0] @ p, p
        return p, p

    def apply(self, points):
        """(positions, normals or None) for these cage points."""
        pos, last = self.positions(points)
        if self.limit is None:
            return pos, None
        return pos, unit_normals(self.limit[1] @ last, self.limit[2] @ last)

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


def _check_output(values, what):
    if not np.isfinite(values).all():
        from .errors import fail
        rows = np.flatnonzero(~np.isfinite(values).all(axis=1))
        fail(f"the refined {what} are not finite (coordinates or knot intervals too extreme for "
             f"float64) at output points", rows)


def unit_normals(t1, t2):
    """Unit ``t1 x t2`` per row, scale-free: each tangent is divided by its largest component
    first (so 1e300 or 1e-320 coordinates neither overflow nor vanish); zero where a tangent
    is zero."""
    t1, t2 = _scaled(t1), _scaled(t2)
    n = np.cross(t1, t2)
    n = _scaled(n)
    length = np.linalg.norm(n, axis=1, keepdims=True)
    return n / np.where(length > 0, length, 1.0)


def _scaled(v):
    v = np.asarray(v, dtype=float)
    big = np.abs(v).max(axis=1, keepdims=True) if v.size else np.ones((len(v), 1))
    return v / np.where(big > 0, big, 1.0)
