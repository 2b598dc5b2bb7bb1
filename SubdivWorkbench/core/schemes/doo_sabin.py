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
from ..stencils import Step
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
    t = cage.topology
    nv = t.n_vertices
    r_off, r_he = t.vertex_rings()
    bd = t.boundary_vertex_mask
    sizes = t.face_sizes
    nmax = int(sizes.max())
    alpha = np.zeros((nmax + 1, nmax + 1))                    # alpha[n, d]
    for n in np.unique(sizes):
        alpha[n, :n] = weights_of_size(int(n))[0]
    start = np.empty(nv + 1, dtype=np.int64)
    _dual_limit_rows(r_off, r_he, t.face_offsets, t.he_face, t.he_tip, t.he_prev,
                     t.face_indices, bd, alpha, True, start, _NO_I, _NO_V)
    nnz = int(start[-1])
    I = np.int32 if nnz < 2 ** 31 - 1 else np.int64
    idx = np.empty(nnz, dtype=I)
    vals = tuple(np.empty(nnz) for _ in range(3))  # separate: scipy copies views
    _dual_limit_rows(r_off, r_he, t.face_offsets, t.he_face, t.he_tip, t.he_prev,
                     t.face_indices, bd, alpha, False, start, idx, vals)
    start = start.astype(I)
    return tuple(sp.csr_matrix((vals[w], idx, start), shape=(nv, nv)) for w in range(3))


_NO_I = np.zeros(0, dtype=np.int32)
_NO_V = (np.zeros(0), np.zeros(0), np.zeros(0))


@njit
def _dual_limit_rows(r_off, r_he, fo, he_face, he_tip, he_prev, face_indices, bd, alpha,
                     count_only, start, idx, vals):
    """Rows of :func:`dual_limit_masks` (its docstring has the rules): with ``count_only`` the
    row offsets, else the columns and the three masks' weights."""
    k = 0
    for v in range(len(r_off) - 1):
        a, b = r_off[v], r_off[v + 1]
        m = b - a
        isb = bd[v]
        n = m + (1 if isb else 0)
        others = 0
        for r in range(m):
            # (a 2-gon, e.g. the V-face of a valence-2 vertex, has none)
            others += max(fo[he_face[r_he[a + r]] + 1] - fo[he_face[r_he[a + r]]] - 3, 0)
        start[v] = k
        if count_only:
            k += 1 + n + others
            continue
        for w in range(3):
            for o in range(1 + n + others):
                vals[w][k + o] = 0.0
        idx[k] = v
        for i in range(n):
            idx[k + 1 + i] = he_tip[r_he[a + i]] if i < m else face_indices[he_prev[r_he[b - 1]]]
        o = k + 1 + n
        for r in range(m):
            h = r_he[a + r]
            f = he_face[h]
            size = fo[f + 1] - fo[f]
            if isb:
                c = (0.0, 0.0, 1.0 / m)          # only the mean of the corners, across
            else:
                ang = 2.0 * np.pi * r / m
                c = (1.0 / m, np.cos(ang), np.sin(ang))
            nxt = r + 1 if r + 1 < n else 0       # corner r lies between spokes r and r + 1
            for w in range(3):
                vals[w][k] += c[w] * alpha[size, 0]
                vals[w][k + 1 + r] += c[w] * alpha[size, 1]
                vals[w][k + 1 + nxt] += c[w] * alpha[size, 1]
            i = h - fo[f]
            for d in range(2, size - 1):
                idx[o] = face_indices[fo[f] + (i + d) % size]
                for w in range(3):
                    vals[w][o] = c[w] * alpha[size, d]
                o += 1
        if isb:                                   # (P_a + 6V + P_b)/8, P_b - P_a, inwards
            vals[0][k] += 0.75
            vals[2][k] -= 0.75
            for s, sign in ((0, 1.0), (m, -1.0)):
                vals[0][k + 1 + s] += 0.125
                vals[1][k + 1 + s] += sign
                vals[2][k + 1 + s] -= 0.125
        k = o
    start[len(r_off) - 1] = k


def sp_csr(val, idx, start, n):
    return sp.csr_matrix((val, idx, start.astype(idx.dtype)), shape=(n, n))
