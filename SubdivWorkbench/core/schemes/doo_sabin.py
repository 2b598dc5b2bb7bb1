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

from ..cage import Cage
from ..stencils import Step, coo
from ..topology import refine_dual
from . import register
from .base import Subdivider


def corner_weights(n):
    """(n, n) Doo-Sabin weights ``alpha[i, j]`` of an n-gon (eq. 3.2; 9/16, 3/16, 3/16, 1/16)."""
    d = np.subtract.outer(np.arange(n), np.arange(n))
    a = (3.0 + 2.0 * np.cos(2.0 * np.pi * d / n)) / (4.0 * n)
    a[np.diag_indices(n)] = (n + 5.0) / (4.0 * n)
    return a


def face_corner_entries(t, weights_of_size, row_of_he=None, scale=None):
    """Triplets ``(row_of_he[h], P_j, scale[h] * W[i, j])`` for every corner h (position i in its
    face) and every corner j of the same face, with ``W = weights_of_size(n)``."""
    rows, cols, vals = [], [], []
    sizes = t.face_sizes
    for n in np.unique(sizes):
        faces = np.flatnonzero(sizes == n)
        base = t.face_offsets[faces]
        W = weights_of_size(int(n))
        i = np.arange(n)
        he_i = base[:, None, None] + i[None, :, None]         # (f, n, 1)
        he_j = base[:, None, None] + i[None, None, :]         # (f, 1, n)
        r = he_i if row_of_he is None else row_of_he[he_i]
        w = np.broadcast_to(W[None], (len(faces), n, n))
        if scale is not None:
            w = w * scale[he_i]
        rows.append(np.broadcast_to(r, w.shape).ravel())
        cols.append(np.broadcast_to(t.face_indices[he_j], w.shape).ravel())
        vals.append(w.ravel())
    return rows, cols, vals


def corner_matrix(t, weights_of_size, boundary, n_rows, boundary_weights=None):
    """CSR matrix of the new corner points (rows ``h``: ``sum_j W[i, j] P_j`` over the face of
    corner h, ``W = weights_of_size(n)``, an (n, n) array) and the
    two points of each boundary half-edge (``boundary_weights``: (n_b, 4) ``[B0 at u, B0 at w,
    B1 at w, B1 at u]``, Chaikin's 3/4, 1/4 by default), built straight in row order: the rows
    of a face are contiguous, ``n`` entries each."""
    sizes = t.face_sizes
    nh = t.n_halfedges
    per_face = sizes * sizes
    f_start = np.zeros(t.n_faces + 1, dtype=np.int64)
    np.cumsum(per_face, out=f_start[1:])
    nnz = int(f_start[-1]) + 4 * len(boundary)
    idx = np.empty(nnz, dtype=np.int32)
    val = np.empty(nnz)
    for n in np.unique(sizes):
        faces = np.flatnonzero(sizes == n)
        base = t.face_offsets[faces]
        W = weights_of_size(int(n))
        slot = f_start[faces][:, None, None] + (np.arange(n)[:, None] * n + np.arange(n))[None]
        idx[slot] = t.face_indices[base[:, None, None] + np.arange(n)[None, None, :]]
        val[slot] = W
    he_face = t.he_face
    i = np.arange(nh) - t.face_offsets[he_face]
    indptr = np.empty(n_rows + 1, dtype=np.int64)
    indptr[:nh] = f_start[he_face] + i * sizes[he_face]
    b0 = int(f_start[-1])
    u, w = t.face_indices[boundary], t.he_tip[boundary]
    # per boundary half-edge u -> w: B0 = a u + b w, B1 = c w + d u (Chaikin: 3/4, 1/4)
    bw = np.tile([0.75, 0.25, 0.75, 0.25], (len(boundary), 1)) if boundary_weights is None \
        else np.asarray(boundary_weights, dtype=float).reshape(len(boundary), 4)
    idx[b0:] = np.stack([u, w, w, u], axis=1).ravel()
    val[b0:] = bw.ravel()
    indptr[nh:nh + 2 * len(boundary)] = b0 + 2 * np.arange(2 * len(boundary))
    indptr[-1] = nnz
    return sp.csr_matrix((val, idx, indptr.astype(np.int32)), shape=(n_rows, t.n_vertices))


def boundary_entries(t, boundary, row0):
    """Triplets of the Chaikin points of each boundary half-edge ``u -> w``."""
    u = t.face_indices[boundary]
    w = t.he_tip[boundary]
    r = row0 + 2 * np.arange(len(boundary))
    return [r, r, r + 1, r + 1], [u, w, u, w], [np.full(len(r), 0.75), np.full(len(r), 0.25),
                                                np.full(len(r), 0.25), np.full(len(r), 0.75)]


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
        holes = np.zeros(child_topo.n_faces, dtype=bool)
        holes[:cage.n_faces] = cage.face_holes
        return holes

    def limit_masks(self, cage):
        return dual_limit_masks(cage, corner_weights)


def dual_limit_masks(cage, weights_of_size):
    """Limit positions and tangents of a dual scheme at the vertices of ``cage``.

    Interior vertex: the centroid of its V-face one level down (every face converges to its
    centroid, SPEC §3) and that V-face's tangent plane ``sum cos(2 pi r/m) Q_r``,
    ``sum sin(2 pi r/m) Q_r`` over its corners ``Q_r`` in ring order. Boundary vertex: the
    quadratic B-spline of the boundary polygon, ``(P_a + 6 V + P_b) / 8``; tangents along
    ``P_b - P_a`` and into the surface towards the mean of its interior corners.
    """
    t = cage.topology
    nv = t.n_vertices
    v_of = t.face_indices
    m = t.vertex_face_count.astype(float)
    bd = t.boundary_vertex_mask
    r = t.he_ring_position.astype(float)
    ang = 2.0 * np.pi * r / m[v_of]
    inner = ~bd[v_of]
    results = []
    for weight in (np.where(inner, 1.0 / m[v_of], 0.0), np.where(inner, np.cos(ang), 0.0),
                   np.where(inner, np.sin(ang), 0.0)):
        rows, cols, vals = face_corner_entries(t, weights_of_size, row_of_he=v_of, scale=weight)
        results.append([rows, cols, vals])
    # boundary vertices: the outgoing boundary half-edge s (v -> b), incoming p (a -> v)
    s = np.flatnonzero(t.he_twin < 0)
    v = v_of[s]
    b = t.he_tip[s]
    start_of = np.full(nv, -1)
    start_of[t.he_tip[s]] = s
    a = v_of[start_of[v]]
    L, T1, T2 = results
    L[0] += [v, v, v]
    L[1] += [a, v, b]
    L[2] += [np.full(len(v), 1 / 8), np.full(len(v), 6 / 8), np.full(len(v), 1 / 8)]
    T1[0] += [v, v]
    T1[1] += [b, a]
    T1[2] += [np.ones(len(v)), -np.ones(len(v))]
    bw = np.where(~inner, 1.0 / m[v_of], 0.0)
    rows, cols, vals = face_corner_entries(t, weights_of_size, row_of_he=v_of, scale=bw)
    T2[0] += rows + [v, v, v]
    T2[1] += cols + [a, v, b]
    T2[2] += vals + [np.full(len(v), -1 / 8), np.full(len(v), -6 / 8), np.full(len(v), -1 / 8)]
    return tuple(coo(*x, (nv, nv)) for x in (L, T1, T2))
