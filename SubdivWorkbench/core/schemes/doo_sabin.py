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
from ..stencils import Step
from ..topology import refine_dual
from . import register
from ._rings import RingRows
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
    rr = RingRows(t)
    bd = t.boundary_vertex_mask
    m = rr.m.astype(float)
    co, pos = rr.corner_owner, rr.spoke_pos[:len(rr.corner_owner)]
    size = t.face_sizes[rr.face]
    extra = size - 3                                          # face vertices not next to v
    per_v = np.bincount(co, weights=extra, minlength=nv).astype(np.int64)
    start = np.zeros(nv + 1, dtype=np.int64)
    np.cumsum(1 + rr.n + per_v, out=start[1:])
    before = np.cumsum(extra) - extra                          # others of earlier corners
    first_extra = before - before[np.searchsorted(co, co)]     # ... of this vertex only
    nnz = int(start[-1])
    idx = np.empty(nnz, dtype=np.int32)
    idx[start[:-1]] = np.arange(nv)
    spoke_slot = start[rr.spoke_owner] + 1 + rr.spoke_pos
    idx[spoke_slot] = rr.spoke_nb
    # the other vertices of each corner's face, d = 2 .. n - 2 steps round from the corner
    other_slot, other_corner, other_d = [], [], []
    for n in np.unique(size[size > 3]):
        c = np.flatnonzero(size == n)
        d = np.arange(2, n - 1)
        f = rr.face[c]
        i = rr.corner[c] - t.face_offsets[f]
        he = t.face_offsets[f][:, None] + (i[:, None] + d[None, :]) % n
        slot = (start[co[c]] + 1 + rr.n[co[c]] + first_extra[c])[:, None] + (d - 2)[None, :]
        idx[slot] = t.face_indices[he]
        other_slot.append(slot.ravel())
        other_corner.append(np.repeat(c, len(d)))
        other_d.append(np.tile(d, len(c)))
    other_slot = np.concatenate(other_slot) if other_slot else np.zeros(0, dtype=np.int64)
    other_corner = np.concatenate(other_corner) if other_corner else np.zeros(0, dtype=np.int64)
    other_d = np.concatenate(other_d) if other_d else np.zeros(0, dtype=np.int64)
    nmax = int(t.face_sizes.max())
    alpha = np.zeros((nmax + 1, nmax + 1))                    # alpha[n, d]
    for n in np.unique(t.face_sizes):
        alpha[n, :n] = weights_of_size(int(n))[0]
    a0, a1 = alpha[size, 0], alpha[size, 1]
    # the corner before each spoke: spoke k lies between corners k - 1 and k
    so, sp = rr.spoke_owner, rr.spoke_pos
    ring_start = t.vertex_rings()[0]
    k_after = np.where(sp < rr.m[so], ring_start[so] + sp, -1)                 # corner k
    prev = sp - 1
    prev = np.where(prev < 0, np.where(bd[so], -1, rr.m[so] - 1), prev)
    k_before = np.where(prev >= 0, ring_start[so] + prev, -1)                  # corner k - 1
    ang = 2.0 * np.pi * pos / np.maximum(m[co], 1.0)
    inner = ~bd[co]
    coefs = (np.where(inner, 1.0 / np.maximum(m[co], 1.0), 0.0), np.where(inner, np.cos(ang), 0.0),
             np.where(inner, np.sin(ang), 0.0))
    # boundary: L (P_a + 6V + P_b)/8, T1 P_b - P_a, T2 mean of the corners - L; b is spoke 0
    bfirst = bd[so] & (sp == 0)
    blast = bd[so] & (sp == rr.m[so])
    extra_self = (np.where(bd, 0.75, 0.0), np.zeros(nv), np.where(bd, -0.75, 0.0))
    extra_spoke = (np.where(bfirst | blast, 0.125, 0.0),
                   np.where(bfirst, 1.0, 0.0) - np.where(blast, 1.0, 0.0),
                   np.where(bfirst | blast, -0.125, 0.0))
    coefs = (coefs[0], coefs[1], coefs[2] + np.where(~inner, 1.0 / np.maximum(m[co], 1.0), 0.0))
    out = []
    for c, es, ep in zip(coefs, extra_self, extra_spoke):
        val = np.empty(nnz)
        val[start[:-1]] = np.bincount(co, weights=c * a0, minlength=nv) + es
        spoke_w = ep + np.where(k_after >= 0, (c * a1)[np.maximum(k_after, 0)], 0.0) \
            + np.where(k_before >= 0, (c * a1)[np.maximum(k_before, 0)], 0.0)
        val[spoke_slot] = spoke_w
        val[other_slot] = c[other_corner] * alpha[size[other_corner], other_d]
        out.append(sp_csr(val, idx, start, nv))
    return tuple(out)


def sp_csr(val, idx, start, n):
    return sp.csr_matrix((val, idx, start.astype(idx.dtype)), shape=(n, n))
