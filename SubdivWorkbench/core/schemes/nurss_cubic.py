"""Cubic NURSS: non-uniform Catmull-Clark (thesis 3.3.3, eqs. 3.17-3.22, fig. 3.25; SPEC §5).

One knot interval ``d(e)`` per edge (``Cage.edge_knot``). Refined points are
``[vertex points (n_v); edge points (n_e); face points (n_f)]`` over the columns ``[P; F]`` as in
Catmull-Clark (``F`` the face points, see :mod:`..stencils`); the topology is
:func:`..topology.refine_primal`.

At a vertex P, ``sigma_P(e)`` is the sum of the intervals of the spokes two steps clockwise and two
steps counter-clockwise from spoke ``e`` (valence 4: twice the spoke straight across). At a boundary
vertex the spokes run from the outgoing to the incoming boundary edge and indices past either end
are mirrored (``-1 -> 1``, ``m -> m - 2``): the missing spokes are reflections of the present ones,
which keeps every sigma equal to ``2 d`` when all intervals are ``d``.

- Face point (3.17-3.18): ``F = sum w_i P_i / sum w_i``, ``w_i = A_i B_i`` (SPEC §5); centroid when
  ``sum w_i = 0``.
- Edge point (3.19-3.21): ``E = a_L F_L + a_R F_R + (1 - a_L - a_R) M``; ``M`` the midpoint when its
  denominator is 0, ``a = 0`` when ``s_L + s_R = 0`` (thesis 4.1.2).
- Vertex point (3.22): ``(n-3)/n V + 3 sum(m_j M_j + f_j F_j) / (n sum(m_j + f_j))``; ``V`` when the
  sum is 0.
- New intervals (fig. 3.25): both halves of an edge get ``d/2``; the edge from the edge point of
  ``e`` to the face point of ``f`` gets ``(d(prev_f e) + d(next_f e)) / 4``. Halves of zero are
  zero, so zero intervals (features) persist.
- Boundaries (not in the thesis, SPEC §5): the 1-D non-uniform cubic rules of SPEC §1 along each
  boundary loop with its edges' intervals (with all intervals equal: Catmull-Clark's boundary
  rule). ``edge-and-corner`` pins boundary vertices with one face (``V' = V``) and mirrors the
  interval across them, so each boundary run between corners is an open B-spline that
  interpolates its corners. Edge sharpness is not a NURSS notion and is ignored (with a warning):
  zero intervals are NURSS' creases.

Limit masks (:meth:`NurssCubic.limit_masks`):

- Regular vertex whose neighbourhood is a tensor-product net (valence 4, its 1-ring faces have
  equal opposite sides, the intervals beyond the ring match): exact, SPEC §1's curve limit and
  tangent in both directions (``u`` along spoke 0, ``v`` along spoke 1).
- Any other interior vertex (extraordinary, or valence 4 with non-tensor intervals): local
  refinement of its 1-ring. The 1-ring of V at the next level depends only on the 1-ring now
  (closed local subdivision ``S_k``, a (2n+1)-square matrix over ``[V, P_j, Q_j]``); from the
  second level on its intervals follow exactly ``h -> h/2``, ``a_j -> (h_{j+1} + a_j)/4``,
  ``b_j -> (h_j + b_j)/4`` and converge geometrically to a stationary pattern. The limit row is
  ``l_inf S_K ... S_1 S_0``: ``S_0`` from this level's actual rules, ``S_1..S_K`` from the
  interval recursion, ``K`` chosen so that the remaining non-stationarity is below
  ``LIMIT_TOLERANCE`` of the ring (the error shrinks like ``4^-K``; ``K`` per ring on the
  compiled path, per batch otherwise), and ``l_inf`` the limit functional of the stationary
  matrix (valence 4: exact tensor product; otherwise the vertex row of ``S_inf^(2^14)``). Tangents
  the same way from ``S_inf``'s two subdominant left eigenvectors (real and imaginary parts of a
  complex pair), oriented counter-clockwise.
- Boundary vertex: the exact 1-D limit point and tangent of the boundary B-spline; across, the
  uniform Catmull-Clark boundary tangent (exact for equal intervals, approximate otherwise).
  Corner: ``V``, tangents along its two boundary edges.

Interior valence-4 vertices with positive intervals (almost all of them after a level or two)
take both of the first two cases in one compiled pass (:func:`_quad_ring_limits`, every ring
quantity a tuple); the others (boundaries, extraordinary vertices, zero intervals with their
eps-limits) the numpy functions, batched by valence. The masks are kept as a :class:`RingLimit`
(one CSR layout for the three, applied in one pass; matrices made when asked for). A level's
rules are compiled too (:func:`_spoke_intervals`, :func:`_face_weights`, :func:`_edge_weights`,
:func:`_vertex_sums`, :func:`_vertex_weights`); the eps-limits stay numpy.
"""

import warnings

import numpy as np
import scipy.sparse as sp

from .._jit import njit
from ..cage import Cage
from ..stencils import (Step, _limit_kernel, coo, csr_apply, limit_apply, rows_matrix,
                        unit_normals)
from ..topology import refine_primal
from . import register
from ._rings import csr_from_blocks
from ._sharp import effective_holes
from .base import Subdivider

#: relative non-stationarity left after the local refinement of the limit masks
LIMIT_TOLERANCE = 1e-6


def _div(num, den, fallback=0.0):
    """``num / den`` where ``den > 0``, else ``fallback`` (the 0/0 guards of thesis 4.1.2)."""
    ok = den > 0
    if ok.all():
        return num / den
    return np.where(ok, num / np.where(ok, den, 1.0), fallback)


# ---- 1-D rules (SPEC §1) ------------------------------------------------------------------------
def curve_edge_weights(d_prev, d, d_next):
    """Edge point of ``P_i P_{i+1}`` (interval ``d``): weights of ``(P_i, P_{i+1})``,
    ``[(d + 2 d_next) P_i + (2 d_prev + d) P_{i+1}] / (2 (d_prev + d + d_next))``; midpoint at 0/0."""
    den = 2.0 * (d_prev + d + d_next)
    return _div(d + 2.0 * d_next, den, 0.5), _div(2.0 * d_prev + d, den, 0.5)


def curve_vertex_weights(d_prev, d):
    """Vertex point ``V_i = P_i / 2 + (d_i E_{i-1} + d_{i-1} E_i) / (2 (d_{i-1} + d_i))``:
    weights of ``(P_i, E_{i-1}, E_i)``; ``V_i = P_i`` when both intervals are 0."""
    den = 2.0 * (d_prev + d)
    return np.where(den > 0, 0.5, 1.0), _div(d, den), _div(d_prev, den)


def curve_limit_weights(d_pp, d_p, d, d_n):
    """Limit point and tangent at ``P_i`` (SPEC §1) from ``d_{i-2}, d_{i-1}, d_i, d_{i+1}``:
    two triples of weights of ``(P_{i-1}, P_i, P_{i+1})``. The tangent is ``L+ - L-`` (its
    direction; ``P_{i+1} - P_{i-1}`` at a triple knot, where the limit is ``P_i``)."""
    s = d_p + d
    ok = s > 0
    dm, dp = d_pp + d_p + d, d_p + d + d_n
    lm_prev, lm_self = _div(d, dm), _div(d_pp + d_p, dm)
    lp_self, lp_next = _div(d + d_n, dp), _div(d_p, dp)
    a, b = _div(d, s), _div(d_p, s)
    L = (np.where(ok, a * lm_prev, 0.0), np.where(ok, a * lm_self + b * lp_self, 1.0),
         np.where(ok, b * lp_next, 0.0))
    T = (np.where(ok, -lm_prev, -1.0), np.where(ok, lp_self - lm_self, 0.0),
         np.where(ok, lp_next, 1.0))
    return L, T


def refine_closed_curve(points, intervals):
    """One step of the non-uniform cubic rule on a closed polygon (``intervals[i]`` on edge
    ``P_i P_{i+1}``): ``(points [V_0, E_0, V_1, E_1, ...], intervals)``."""
    P = np.asarray(points, dtype=float)
    d = np.asarray(intervals, dtype=float)
    dp, dn = np.roll(d, 1), np.roll(d, -1)
    w0, w1 = curve_edge_weights(dp, d, dn)
    E = w0[:, None] * P + w1[:, None] * np.roll(P, -1, axis=0)
    wv, wa, wb = curve_vertex_weights(dp, d)
    V = wv[:, None] * P + wa[:, None] * np.roll(E, 1, axis=0) + wb[:, None] * E
    out = np.empty((2 * len(P),) + P.shape[1:])
    out[0::2], out[1::2] = V, E
    return out, np.repeat(d / 2.0, 2)


# ---- the surface rules ---------------------------------------------------------------------------
def _reflect(i, n):
    """Indices mirrored into ``0 .. n-1`` (``-1 -> 1``, ``n -> n - 2``)."""
    for _ in range(4):
        i = np.where(i < 0, -i, i)
        i = np.where(i > n - 1, 2 * (n - 1) - i, i)
    return np.clip(i, 0, np.maximum(n - 1, 0))


def _boundary_sigma(t, d, bh, so, last):
    """sigma at boundary vertices: their spokes from the outgoing to the incoming boundary edge
    (counter-clockwise), indices past either end mirrored. Written into ``so`` (at the outgoing
    spokes) and ``last`` (at the incoming boundary spoke, per vertex)."""
    rot, he_edge = t.he_rot, t.he_edge
    nb = len(bh)
    cols = [bh]
    cur = bh
    while True:                                  # walk counter-clockwise to the boundary
        step = np.where(cur >= 0, rot[np.maximum(cur, 0)], -1)
        if not (step >= 0).any():
            break
        cols.append(step)
        cur = step
    H = np.stack(cols, axis=1)                   # outgoing spokes, -1 padded
    ar = np.arange(nb)
    m_out = (H >= 0).sum(axis=1)
    incoming = t.he_prev[H[ar, m_out - 1]]
    n = m_out + 1
    D = np.zeros((nb, H.shape[1] + 1))
    D[:, :-1] = np.where(H >= 0, d[he_edge[np.maximum(H, 0)]], 0.0)
    D[ar, m_out] = d[he_edge[incoming]]
    k = np.arange(D.shape[1])[None, :]
    nn = n[:, None]
    sig = D[ar[:, None], _reflect(k + 2, nn)] + D[ar[:, None], _reflect(k - 2, nn)]
    out = H >= 0
    so[H[out]] = sig[:, :-1][out]
    last[t.face_indices[bh]] = sig[ar, m_out]


def _eps_face_weights(A, B, owner=None):
    """Face-point weights ``A_i B_i`` (eq. 3.18) of faces where all of them vanish, as the limit
    when every zero interval is the same small ``eps`` (``A_i = 0`` is a sum of six zero
    intervals, ``6 eps``): the lowest-order terms. With zero intervals across the face only in one
    direction this is the 1-D rule in the other (the tensor product), where the centroid would
    not be; with all of them zero it is the centroid (thesis 4.1.2). ``A, B``: (f, 4) per face,
    or flat per corner with ``owner`` its face."""
    zA, zB = A <= 0, B <= 0
    order = zA.astype(np.int8) + zB
    coef = np.where(zA, 6.0, A) * np.where(zB, 6.0, B)
    if owner is None:
        low = order.min(axis=-1, keepdims=True)
        return np.where(order == low, coef, 0.0)
    low = np.full(int(owner.max()) + 1, 9, dtype=np.int8)
    np.minimum.at(low, owner, order)
    return np.where(order == low[owner], coef, 0.0)


def _eps_vertex_weights(owner, h_prev, h_next, h_prev2, h_next2, h, n_owner):
    """Vertex-rule weights ``m_j, f_j`` (eq. 3.22) of vertices where all of them vanish although
    some spokes are not zero (e.g. a crease: two opposite zero spokes), as the limit of the rule
    when every zero interval is the same small ``eps``: the terms of lowest order in eps, with
    their leading coefficients. This is the tensor-product rule where the net is one (a triple
    knot across a crease gives the 1-D vertex rule along it), where the thesis' ``V' = V`` would
    leave the vertex behind forever. Vertices whose spokes are all zero get no weights
    (``V' = V``, thesis 4.1.2). Arrays per spoke, ``owner`` its vertex; returns
    ``(m, f, live)``."""
    def pair(x, y):
        both = (x == 0) & (y == 0)
        return both.astype(np.int8), np.where(both, 2.0, x + y)

    o1, c1 = pair(h_prev, h_next)
    o2, c2 = pair(h_prev2, h_next2)
    om, cm = o1 + o2, 0.5 * c1 * c2
    of = (h_prev == 0).astype(np.int8) + (h_next2 == 0)
    cf = np.where(h_prev == 0, 1.0, h_prev) * np.where(h_next2 == 0, 1.0, h_next2)
    low = np.full(n_owner, 9, dtype=np.int8)
    np.minimum.at(low, owner, np.minimum(om, of))
    live = np.bincount(owner, weights=(h > 0).astype(float), minlength=n_owner) > 0
    keep = live[owner]
    m = np.where(keep & (om == low[owner]), cm, 0.0)
    f = np.where(keep & (of == low[owner]), cf, 0.0)
    return m, f, live


def _corners(cage):
    """Boundary vertices pinned by ``edge-and-corner`` (one incident face)."""
    t = cage.topology
    if cage.boundary != "edge-and-corner":
        return np.zeros(t.n_vertices, dtype=bool)
    return t.boundary_vertex_mask & (t.vertex_face_count == 1)


class _Rules:
    """Every weight of one level (eqs. 3.17-3.22 and the boundary curves), as arrays.

    Per half-edge ``h``: ``dh`` its interval, ``so`` / ``st`` sigma at its origin / tip,
    ``face_w`` its corner's normalised face-point weight, ``vP`` / ``vF`` the weights of its tip
    and of its face point in the vertex point of its origin. Per edge (primary half-edge ``a``):
    ``mu0, mu1`` the M weights of ``edge_vertices[e, 0], [e, 1]``, ``aL, aR`` the weights of the
    faces of ``a`` and of its twin, or the boundary curve weights. Per vertex: ``self_w``; per
    boundary vertex the weights ``b_out_w``, ``b_in_w`` of its two boundary neighbours.
    """

    def __init__(self, t, d, corner):
        self.t = t
        nv, nh = t.n_vertices, t.n_halfedges
        nxt, prv, twin, tip, fi = t.he_next, t.he_prev, t.he_twin, t.he_tip, t.face_indices
        dh = self.dh = d[t.he_edge]
        bd = t.boundary_vertex_mask
        bh = self.boundary = np.flatnonzero(twin < 0)
        # ---- the spokes around the origin of every half-edge. A twin has its half-edge's
        # interval, so the next spoke counter-clockwise (twin(prev h)) has d(prev h), the next
        # clockwise (next(twin h)) d(next) of the twin, and two steps on d(prev) of rot(h).
        # h_next = d(prev h), h_prev = d(next twin h), h_next2 = d(prev rot h); two steps
        # clockwise: the same spoke as two steps counter-clockwise at valence 4 (boundary
        # vertices' values are fixed below)
        h_next, h_prev, h_next2, h_prev2, so = (np.empty(nh) for _ in range(5))
        _spoke_intervals(dh, prv, nxt, twin, t.he_rot, t.he_rot_cw if (t.valence != 4).any()
                         else twin, t.valence[fi], h_next, h_prev, h_next2, h_prev2, so)
        self.so = so                                               # sigma at the origin
        last = np.zeros(nv)
        if len(bh):
            _boundary_sigma(t, d, bh, so, last)
        st = self.st = (so[twin] if not len(bh) else
                        np.where(twin >= 0, so[np.maximum(twin, 0)], last[tip]))
        # ---- face points (3.17, 3.18): w_i = A_i B_i, with go = d + sigma at the origin of a
        # side, gt = d + sigma at its tip: A_i = gt(side i) + go(side i-2),
        # B_i = go(side i-1) + gt(side i+1)
        face_w = self.face_w = np.empty(nh)
        flat_f = np.zeros(t.n_faces, dtype=np.bool_)
        _face_weights(t.face_offsets, nxt, prv, dh, so, st, face_w, flat_f)
        flat = np.flatnonzero(flat_f)
        if len(flat):                                 # zero intervals: the eps-limit
            sel = np.flatnonzero(np.isin(t.he_face, flat))
            gt = dh[sel] + st[sel]
            pp, p1, n1 = prv[prv[sel]], prv[sel], nxt[sel]
            A = gt + dh[pp] + so[pp]
            B = dh[p1] + so[p1] + dh[n1] + st[n1]
            w = _eps_face_weights(A, B, t.he_face[sel])
            W = np.bincount(t.he_face[sel], weights=w, minlength=t.n_faces)
            face_w[sel] = _div(w, W[t.he_face[sel]], 1.0 / t.face_sizes[t.he_face[sel]])
        # ---- edge points (3.19-3.21)
        mu0, mu1, aL, aR = (np.empty(t.n_edges) for _ in range(4))
        _edge_weights(t.edge_he, d, dh, so, st, prv, nxt, mu0, mu1, aL, aR)
        # boundary: the 1-D rule along each loop
        out_he = np.full(nv, -1, dtype=np.int64)
        in_he = np.full(nv, -1, dtype=np.int64)
        out_he[fi[bh]] = bh
        in_he[tip[bh]] = bh
        self.out_he, self.in_he = out_he, in_he
        self.bw0, self.bw1 = np.zeros(nh), np.zeros(nh)
        if len(bh):
            u, wv_ = fi[bh], tip[bh]
            d_b = dh[bh]
            d_prev = np.where(corner[u], d_b, dh[in_he[u]])
            d_next = np.where(corner[wv_], d_b, dh[out_he[wv_]])
            bw0, bw1 = curve_edge_weights(d_prev, d_b, d_next)
            eb = t.he_edge[bh]                      # their primary half-edge is bh itself
            mu0[eb], mu1[eb], aL[eb], aR[eb] = bw0, bw1, 0.0, 0.0
            self.bw0[bh], self.bw1[bh] = bw0, bw1
        self.mu0, self.mu1, self.aL, self.aR = mu0, mu1, aL, aR
        # ---- vertex points (3.22), per outgoing half-edge (spoke j of its origin)
        mw, fw, total = np.empty(nh), np.empty(nh), np.zeros(nv)
        _vertex_sums(fi, h_prev, h_next, h_next2, so, mw, fw, total)  # fw: face j, j+1
        flat = np.flatnonzero((total <= 0) & ~bd)
        if len(flat):                                 # zero intervals: the eps-limit
            sel = np.flatnonzero(np.isin(fi, flat))
            mw[sel], fw[sel], live = _eps_vertex_weights(
                fi[sel], h_prev[sel], h_next[sel], h_prev2[sel], h_next2[sel], dh[sel], nv)
            total = np.bincount(fi, weights=mw + fw, minlength=nv)
        nval = t.valence.astype(float)
        coef = _div(3.0, nval * total)
        if len(bh):
            coef[bd] = 0.0
        self_w = np.where(total > 0, (nval - 3.0) / np.maximum(nval, 1.0), 1.0)
        self.vP, self.vF = np.empty(nh), np.empty(nh)
        _vertex_weights(fi, coef, mw, fw, dh, so, st, self_w, self.vP, self.vF)
        # boundary vertices: V = wv V + wa E_{i-1} + wb E_i along the loop
        bv = self.boundary_vertices = np.flatnonzero(bd)
        self.b_out_w = self.b_in_w = np.zeros(0)
        if len(bv):
            s_, p_ = out_he[bv], in_he[bv]
            wv, wa, wb = curve_vertex_weights(dh[p_], dh[s_])
            pin = corner[bv]
            wv, wa, wb = np.where(pin, 1.0, wv), np.where(pin, 0.0, wa), np.where(pin, 0.0, wb)
            self_w[bv] = wv + wa * self.bw1[p_] + wb * self.bw0[s_]
            self.b_out_w, self.b_in_w = wb * self.bw1[s_], wa * self.bw0[p_]
        self.self_w = self_w

    # ---- matrix blocks -----------------------------------------------------------------------
    def vertex_block(self):
        """The vertex rows (columns ``[P; F]``) as ``(indptr, indices, data)``: per vertex
        ``[V, its spokes' tips, their faces, (boundary neighbours)]``, each half-edge placed by
        its ring position, so no sort is needed."""
        t = self.t
        nv = t.n_vertices
        fi = t.face_indices
        m = t.vertex_face_count
        bv = self.boundary_vertices
        extra = np.zeros(nv, dtype=np.int64)
        extra[bv] = 2
        indptr = np.zeros(nv + 1, dtype=np.int64)
        np.cumsum(1 + 2 * m + extra, out=indptr[1:])
        nnz = int(indptr[-1])
        idx = np.empty(nnz, dtype=np.int32 if nnz < 2 ** 31 and nv + t.n_faces < 2 ** 31
                       else np.int64)
        val = np.empty(nnz)
        idx[indptr[:-1]] = np.arange(nv)
        val[indptr[:-1]] = self.self_w
        slot = indptr[:-1][fi] + 1 + t.he_ring_position
        idx[slot] = t.he_tip
        val[slot] = self.vP
        slot += m[fi]
        idx[slot] = nv + t.he_face
        val[slot] = self.vF
        if len(bv):
            end = indptr[bv + 1]
            idx[end - 2], val[end - 2] = t.he_tip[self.out_he[bv]], self.b_out_w
            idx[end - 1], val[end - 1] = fi[self.in_he[bv]], self.b_in_w
        return indptr, idx, val

    def edge_block(self):
        t = self.t
        nv, ne = t.n_vertices, t.n_edges
        ev, ef = t.edge_vertices, t.edge_faces
        inner = ef[:, 1] >= 0
        one = 1.0 - self.aL - self.aR
        idx = np.stack([ev[:, 0], ev[:, 1], nv + ef[:, 0],
                        nv + np.where(inner, ef[:, 1], ef[:, 0])], 1)
        val = np.stack([one * self.mu0, one * self.mu1, self.aL, self.aR], 1)
        return 4 * np.arange(ne + 1), idx.ravel(), val.ravel()

    def face_matrix(self):
        t = self.t
        return rows_matrix(t.face_offsets, t.face_indices, self.face_w, t.n_vertices)

    # ---- per half-edge views (limit masks) ---------------------------------------------------
    def spoke_coefficients(self, R):
        """M weights ``(muV, muP)`` and face weights ``(a_own, a_twin)`` of the edge points of
        the spokes ``R`` (outgoing half-edges), oriented from their origin."""
        t = self.t
        e = t.he_edge[R]
        prim = t.edge_he[e, 0] == R
        muV = np.where(prim, self.mu0[e], self.mu1[e])
        muP = np.where(prim, self.mu1[e], self.mu0[e])
        return muV, muP, np.where(prim, self.aL[e], self.aR[e]), np.where(prim, self.aR[e],
                                                                          self.aL[e])

@njit
def _spoke_intervals(dh, prv, nxt, twin, rot, rot_cw, val_o, h_next, h_prev, h_next2, h_prev2,
                     so):
    """Per half-edge h (spoke of its origin): the intervals of the spokes one step
    counter-clockwise (``h_next``) and clockwise (``h_prev``), two steps (``h_next2``,
    ``h_prev2``) and sigma = ``h_next2 + h_prev2`` (missing neighbours at a boundary read
    index 0: those are fixed by :func:`_boundary_sigma`)."""
    for h in range(len(dh)):
        tw = max(twin[h], 0)
        r = max(rot[h], 0)
        h_next[h] = dh[prv[h]]
        h_prev[h] = dh[nxt[tw]]
        n2 = dh[prv[r]]
        h_next2[h] = n2
        if val_o[h] != 4:
            c = max(rot_cw[max(rot_cw[h], 0)], 0)
            p2 = dh[c]
        else:
            p2 = n2
        h_prev2[h] = p2
        so[h] = n2 + p2


@njit
def _face_weights(offsets, nxt, prv, dh, so, st, face_w, flat):
    """Face-point weights ``A_i B_i / sum`` (eq. 3.18) per corner; faces whose weights all
    vanish get ``1/n`` and are marked in ``flat`` (for the eps-limit)."""
    for f in range(len(offsets) - 1):
        lo, hi = offsets[f], offsets[f + 1]
        W = 0.0
        for h in range(lo, hi):
            p = prv[h]
            pp = prv[p]
            n = nxt[h]
            A = (dh[h] + st[h]) + (dh[pp] + so[pp])
            B = (dh[p] + so[p]) + (dh[n] + st[n])
            face_w[h] = A * B
            W += A * B
        if W > 0:
            for h in range(lo, hi):
                face_w[h] /= W
        else:
            flat[f] = True
            for h in range(lo, hi):
                face_w[h] = 1.0 / (hi - lo)


@njit
def _edge_weights(edge_he, d, dh, so, st, prv, nxt, mu0, mu1, aL, aR):
    """Edge points (3.19-3.21): the M weights ``mu0, mu1`` of the edge's two vertices and the
    weights ``aL, aR`` of its two face points (boundary edges: set after, by the curve rule)."""
    for e in range(len(d)):
        a, b = edge_he[e, 0], edge_he[e, 1]
        soa, sta = so[a], st[a]
        den = 2.0 * d[e] + soa + sta
        if den > 0:
            mu0[e], mu1[e] = (d[e] + sta) / den, (d[e] + soa) / den
        else:
            mu0[e], mu1[e] = 0.5, 0.5
        sL = dh[prv[a]] + dh[nxt[a]]
        sR = dh[prv[b]] + dh[nxt[b]] if b >= 0 else 0.0
        S = 2.0 * (sL + sR)
        if S > 0:
            aL[e], aR[e] = sR / S, sL / S
        else:
            aL[e], aR[e] = 0.0, 0.0


@njit
def _vertex_sums(fi, h_prev, h_next, h_next2, so, mw, fw, total):
    """Vertex rule (3.22) per spoke: ``m_j = (h_prev + h_next) sigma / 2``, ``f_j = h_prev
    h_next2`` and their sum per vertex."""
    for h in range(len(fi)):
        m = 0.5 * (h_prev[h] + h_next[h]) * so[h]
        f = h_prev[h] * h_next2[h]
        mw[h] = m
        fw[h] = f
        total[fi[h]] += m + f


@njit
def _vertex_weights(fi, coef, mw, fw, dh, so, st, self_w, vP, vF):
    """Vertex rule (3.22): the weights of each spoke's tip (``vP``, through its edge point's
    midpoint part) and face point (``vF``), and the vertex's own weight added into
    ``self_w``."""
    for h in range(len(fi)):
        c = coef[fi[h]]
        cm = c * mw[h]
        go, gt = dh[h] + so[h], dh[h] + st[h]
        den = go + gt                                 # 2 d + sigma_origin + sigma_tip
        mv, mp = (gt / den, go / den) if den > 0 else (0.5, 0.5)
        self_w[fi[h]] += cm * mv
        vP[h] = cm * mp
        vF[h] = c * fw[h]


def child_knots(t, d, dh):
    """(n_e', 2) intervals of the refined edges (fig. 3.25, SPEC §5), both ends equal:
    ``2e, 2e+1 -> d/2``; ``2 n_e + h -> (d(prev h) + d(next h)) / 4``."""
    ne = t.n_edges
    k = np.empty(2 * ne + t.n_halfedges)
    k[:2 * ne].reshape(ne, 2)[:] = 0.5 * d[:, None]
    np.add(dh[t.he_prev], dh[t.he_next], out=k[2 * ne:])
    k[2 * ne:] *= 0.25
    # one value per edge, seen at both ends (a read-only view, no copy)
    return np.broadcast_to(k[:, None], (len(k), 2))


def _edge_intervals(cage):
    """One interval per edge: :meth:`Cage.edge_knot`, or straight from a level made here."""
    k = cage.edge_knots
    if k.ndim == 2 and k.strides[1] == 0 and not k.flags.writeable:
        return k[:, 0]
    return cage.edge_knot()


def _warn_sharpness(cage, name):
    if np.any(np.asarray(cage.edge_sharpness) > 0) or np.any(
            np.asarray(cage.vertex_sharpness) > 0):
        warnings.warn(f"{name}: edge and vertex sharpness are ignored (use zero knot intervals "
                      f"for creases)", stacklevel=3)


@register
class NurssCubic(Subdivider):
    """Cubic NURSS (non-uniform Catmull-Clark) of any polygon cage; see the module docstring."""

    name = "nurss-cubic"

    def grow(self, v, e, f, h, b):
        return v + e + f, 2 * e + h, h, 4 * h, 2 * b

    def check(self, cage):
        _edge_intervals(cage)               # raises on (i, j) != (j, i)
        _warn_sharpness(cage, self.name)

    def step(self, cage):
        t = cage.topology
        nv, ne, nf = t.n_vertices, t.n_edges, t.n_faces
        d = _edge_intervals(cage)
        r = _Rules(t, d, _corners(cage))
        B = csr_from_blocks([r.vertex_block(), r.edge_block(),
                             (np.arange(nf + 1), nv + np.arange(nf), np.ones(nf))],
                            (nv + ne + nf, nv + nf))
        A = r.face_matrix()
        knots = child_knots(t, d, r.dh)
        holes = effective_holes(cage)[t.he_face]
        child = Cage.from_topology(None, refine_primal(t), edge_knots=knots,
                                   boundary=cage.boundary, crease_method=cage.crease_method,
                                   default_knot=cage.default_knot, face_holes=holes)
        return Step(B, A), child

    def limit_masks(self, cage):
        t = cage.topology
        nv = t.n_vertices
        if not t.is_quad:
            # the limit of a vertex is that of its child (primal: same index): one step first
            step, child = self.step(cage)
            M = step.matrix()
            return tuple((x[:nv] @ M).tocsr() for x in self.limit_masks(child))
        return limit_masks_quads(cage)

    def limit_operator(self, cage):
        if not cage.topology.is_quad:
            return self.limit_masks(cage)
        return limit_operator_quads(cage)


# ---- limit masks -----------------------------------------------------------------------------
def limit_masks_quads(cage):
    """``(L, T1, T2)`` of an all-quad cage (see the module docstring) as CSR matrices."""
    return limit_operator_quads(cage).matrices()


def limit_operator_quads(cage):
    """The limit masks of an all-quad cage as a :class:`RingLimit` (applied without building the
    matrices). Interior valence-4 vertices with positive intervals get their rows from
    :func:`_quad_ring_limits` (compiled: the closed form on tensor-product nets, the local
    refinement otherwise), the rest (boundaries, extraordinary vertices, zero intervals) from
    the numpy rules below, as a few special rows."""
    t = cage.topology
    nv = t.n_vertices
    corner = _corners(cage)
    r = _Rules(t, _edge_intervals(cage), corner)
    r_off, r_he = t.vertex_rings()
    count = np.diff(r_off)
    interior = ~t.boundary_vertex_mask
    fast = interior & (count == 4)
    start = np.zeros(nv + 1, dtype=np.int64)
    start[1:][fast] = 9
    np.cumsum(start, out=start)
    I = np.int32 if int(start[-1]) < 2 ** 31 - 1 else np.int64
    start = start.astype(I)
    idx = np.zeros(int(start[-1]), dtype=I)
    vals = tuple(np.zeros(len(idx)) for _ in range(3))
    # in the order of their first spoke: neighbouring rings share faces, so the gathers hit cache
    first = np.full(t.n_halfedges, -1, dtype=np.int64)
    fv = np.flatnonzero(fast)
    first[r_he[r_off[fv]]] = fv
    vs = first[first >= 0]
    status = np.zeros(nv, dtype=np.int8)
    if len(vs):
        _quad_ring_limits(vs, r_off, r_he, t.he_next, t.he_prev, t.he_tip, t.face_indices,
                          t.he_edge, np.ascontiguousarray(t.edge_he[:, 0]), r.dh, r.face_w,
                          r.mu0, r.mu1, r.aL, r.aR, r.self_w, r.vP, r.vF, r.st, r.so,
                          t.valence, t.boundary_vertex_mask, LIMIT_TOLERANCE, start, idx, *vals,
                          status)
    rows = np.flatnonzero(~fast | (status != 0))
    trip = [[[], [], []] for _ in range(3)]
    _boundary_limits(t, r, corner, trip)
    inner = rows[interior[rows]]
    for n in np.unique(count[inner]):
        sel = inner[count[inner] == n]
        for lo in range(0, len(sel), 100000):
            _interior_limits(t, r, sel[lo:lo + 100000], int(n), r_off, r_he, trip)
    q = np.full(nv, -1, dtype=np.int64)
    q[rows] = np.arange(len(rows))
    for x in trip:                                   # rows of the special vertices, compacted
        if x[0]:
            x[0] = [q[np.concatenate(x[0])]]
    mats = tuple(coo(*x, (len(rows), nv)) for x in trip)
    return RingLimit(start, idx, vals, rows, mats)


class RingLimit:
    """Limit masks as one CSR layout ``(start, idx)`` with three value arrays (positions and the
    two tangents; rows of the compiled vertices, the others empty or ignored) plus the CSR rows
    of a few special vertices ``rows`` (``special``: three matrices of ``len(rows)`` rows), which
    replace theirs. :meth:`apply` uses them as they are; :meth:`matrices` merges them."""

    def __init__(self, start, idx, vals, rows, special):
        self.start, self.idx, self.vals = start, idx, vals
        self.rows, self.special = rows, special
        self.n_rows = len(start) - 1

    def matrices(self):
        """``(L, T1, T2)``: CSR matrices (rows and columns: this level's vertices)."""
        nv = self.n_rows
        replaced = np.zeros(nv, dtype=np.bool_)
        replaced[self.rows] = True
        out = []
        for which in range(3):
            m = self.special[which].tocsr()
            length = np.diff(self.start).astype(np.int64)
            length[self.rows] = np.diff(m.indptr)
            indptr = np.zeros(nv + 1, dtype=np.int64)
            np.cumsum(length, out=indptr[1:])
            I = np.int32 if int(indptr[-1]) < 2 ** 31 - 1 else np.int64
            indptr = indptr.astype(I)
            idx = np.empty(int(indptr[-1]), dtype=I)
            val = np.empty(len(idx))
            _merge_rows(self.start, self.idx, self.vals[which], replaced, self.rows, m.indptr,
                        m.indices, m.data, indptr, idx, val)
            out.append(sp.csr_matrix((val, idx, indptr), shape=(nv, nv)))
        return tuple(out)

    def apply(self, points, normals=True):
        """``(limit positions, unit normals or None)`` in one pass over the compiled rows, then
        the special rows."""
        p = np.ascontiguousarray(points, dtype=float)
        if p.ndim != 2 or p.shape[1] != 3:
            L, T1, T2 = self.matrices()
            pos = csr_apply(L, p)
            return pos, (unit_normals(csr_apply(T1, p), csr_apply(T2, p)) if normals else None)
        n = self.n_rows
        pos = np.empty((n, 3))
        nrm = np.empty((n, 3))
        s, i, v = self.start, self.idx, self.vals
        _limit_kernel(s, i, v[0], s, i, v[1], s, i, v[2], p, pos, nrm)
        if len(self.rows):
            pos[self.rows], nrm[self.rows] = limit_apply(*self.special, p)
        return pos, (nrm if normals else None)


@njit
def _merge_rows(start, idx, val, replaced, rows, m_ptr, m_idx, m_val, indptr, out_idx, out_val):
    """Rows of ``(start, idx, val)``, those marked ``replaced`` taken from the CSR rows
    ``m_*`` instead (row ``k`` of ``m`` is row ``rows[k]``), written at ``indptr``."""
    for v in range(len(start) - 1):
        if replaced[v]:
            continue
        o = indptr[v]
        for k in range(start[v], start[v + 1]):
            out_idx[o] = idx[k]
            out_val[o] = val[k]
            o += 1
    for k in range(len(rows)):
        o = indptr[rows[k]]
        for s in range(m_ptr[k], m_ptr[k + 1]):
            out_idx[o] = m_idx[s]
            out_val[o] = m_val[s]
            o += 1


# ---- the compiled valence-4 limit ------------------------------------------------------------
# One ring at a time, every quantity a tuple (kept in registers): the ring of V is
# [V, P_0..P_3, Q_0..Q_3]; a face tuple f_j = (its four normalised weights A_i B_i / sum (eq.
# 3.18) at V, P_j, Q_j, P_j+1; a_own_j, a_twin_j (eq. 3.21) of the edge point of spoke j from
# face j and face j-1). The numpy functions further down (_local_coefficients, _left_apply) are
# the same rules for rings of any valence, and the tests check the two against each other.
@njit
def _curve_limit1(d_pp, d_p, d, d_n):
    """:func:`curve_limit_weights` of one vertex: ``(L, T)``, weights of ``(P_-1, P, P_+1)``."""
    s = d_p + d
    if not s > 0:
        return (0.0, 1.0, 0.0), (-1.0, 0.0, 1.0)
    dm, dp = d_pp + d_p + d, d_p + d + d_n
    lm_prev = d / dm if dm > 0 else 0.0
    lm_self = (d_pp + d_p) / dm if dm > 0 else 0.0
    lp_self = (d + d_n) / dp if dp > 0 else 0.0
    lp_next = d_p / dp if dp > 0 else 0.0
    a, b = d / s, d_p / s
    return ((a * lm_prev, a * lm_self + b * lp_self, b * lp_next),
            (-lm_prev, lp_self - lm_self, lp_next))


@njit
def _tensor9(u, v):
    """:func:`_tensor_ring` of one vertex (``u``: weights of ``P_2, V, P_0``; ``v``: of
    ``P_3, V, P_1``)."""
    return (u[1] * v[1], u[2] * v[1], u[1] * v[2], u[0] * v[1], u[1] * v[0],
            u[2] * v[2], u[0] * v[2], u[0] * v[0], u[2] * v[0])


@njit
def _tensor_rows(c, h):
    """:func:`_tensor_limit` of one vertex: spokes ``h``, intervals ``c`` beyond the ring."""
    Lu, Tu = _curve_limit1(c[2], h[2], h[0], c[0])
    Lv, Tv = _curve_limit1(c[3], h[3], h[1], c[1])
    return _tensor9(Lu, Lv), _tensor9(Tu, Lv), _tensor9(Lu, Tv)


@njit
def _face1(hj, aj, bj, hj1, sVj, sVj1, bjm, aj1, hjm):
    """Face j of a stationary ring (:func:`_ring_face_weights`, positive intervals)."""
    go0, go1, go2, go3 = hj + sVj, aj + 2.0 * bjm, 3.0 * bj, 3.0 * hj1
    gt0, gt1, gt2, gt3 = 3.0 * hj, 3.0 * aj, bj + 2.0 * aj1, hj1 + sVj1
    w0 = (gt0 + go2) * (go3 + gt1)
    w1 = (gt1 + go3) * (go0 + gt2)
    w2 = (gt2 + go0) * (go1 + gt3)
    w3 = (gt3 + go1) * (go2 + gt0)
    W = 1.0 / (w0 + w1 + w2 + w3)
    s_own, s_twin = hj1 + aj, hjm + bjm
    S = 0.5 / (s_own + s_twin)
    return (w0 * W, w1 * W, w2 * W, w3 * W, s_twin * S, s_own * S)


@njit
def _faces4(h, a, b, sV):
    return (_face1(h[0], a[0], b[0], h[1], sV[0], sV[1], b[3], a[1], h[3]),
            _face1(h[1], a[1], b[1], h[2], sV[1], sV[2], b[0], a[2], h[0]),
            _face1(h[2], a[2], b[2], h[3], sV[2], sV[3], b[1], a[3], h[1]),
            _face1(h[3], a[3], b[3], h[0], sV[3], sV[0], b[2], a[0], h[2]))


@njit
def _vertex4(h):
    """The vertex rule of valence-4 spokes ``h`` (:func:`_local_vertex`): ``(muV, muP, vc, vP,
    vF)``."""
    sV = (2.0 * h[2], 2.0 * h[3], 2.0 * h[0], 2.0 * h[1])
    den = (4.0 * h[0] + sV[0], 4.0 * h[1] + sV[1], 4.0 * h[2] + sV[2], 4.0 * h[3] + sV[3])
    muV = (3.0 * h[0] / den[0], 3.0 * h[1] / den[1], 3.0 * h[2] / den[2], 3.0 * h[3] / den[3])
    muP = ((h[0] + sV[0]) / den[0], (h[1] + sV[1]) / den[1], (h[2] + sV[2]) / den[2],
           (h[3] + sV[3]) / den[3])
    mw = (0.5 * (h[3] + h[1]) * sV[0], 0.5 * (h[0] + h[2]) * sV[1],
          0.5 * (h[1] + h[3]) * sV[2], 0.5 * (h[2] + h[0]) * sV[3])
    fv = (h[3] * h[2], h[0] * h[3], h[1] * h[0], h[2] * h[1])
    total = mw[0] + mw[1] + mw[2] + mw[3] + fv[0] + fv[1] + fv[2] + fv[3]
    coef = 3.0 / (4.0 * total)
    vc = 0.25 + coef * (mw[0] * muV[0] + mw[1] * muV[1] + mw[2] * muV[2] + mw[3] * muV[3])
    vP = (coef * mw[0] * muP[0], coef * mw[1] * muP[1], coef * mw[2] * muP[2],
          coef * mw[3] * muP[3])
    vF = (coef * fv[0], coef * fv[1], coef * fv[2], coef * fv[3])
    return sV, muV, muP, vc, vP, vF


@njit
def _apply9(l, f0, f1, f2, f3, muV, muP, vc, vP, vF):
    """``l S`` for one row ``l`` and the ring matrix ``S`` (:func:`_left_apply_kernel`)."""
    lV = l[0]
    g0 = lV * vF[0] + l[1] * f0[4] + l[2] * f1[5] + l[5]
    g1 = lV * vF[1] + l[2] * f1[4] + l[3] * f2[5] + l[6]
    g2 = lV * vF[2] + l[3] * f2[4] + l[4] * f3[5] + l[7]
    g3 = lV * vF[3] + l[4] * f3[4] + l[1] * f0[5] + l[8]
    o0 = l[1] * (1.0 - f0[4] - f0[5])
    o1 = l[2] * (1.0 - f1[4] - f1[5])
    o2 = l[3] * (1.0 - f2[4] - f2[5])
    o3 = l[4] * (1.0 - f3[4] - f3[5])
    V = (lV * vc + o0 * muV[0] + g0 * f0[0] + o1 * muV[1] + g1 * f1[0]
         + o2 * muV[2] + g2 * f2[0] + o3 * muV[3] + g3 * f3[0])
    return (V,
            lV * vP[0] + o0 * muP[0] + g0 * f0[1] + g3 * f3[3],
            lV * vP[1] + o1 * muP[1] + g1 * f1[1] + g0 * f0[3],
            lV * vP[2] + o2 * muP[2] + g2 * f2[1] + g1 * f1[3],
            lV * vP[3] + o3 * muP[3] + g3 * f3[1] + g2 * f2[3],
            g0 * f0[2], g1 * f1[2], g2 * f2[2], g3 * f3[2])


@njit
def _keep9(L, T):
    """:func:`_keep_tangents` of one tangent row ``T`` (``L`` the limit row)."""
    s = T[0] + T[1] + T[2] + T[3] + T[4] + T[5] + T[6] + T[7] + T[8]
    t = (T[0] - s * L[0], T[1] - s * L[1], T[2] - s * L[2], T[3] - s * L[3], T[4] - s * L[4],
         T[5] - s * L[5], T[6] - s * L[6], T[7] - s * L[7], T[8] - s * L[8])
    big = max(abs(t[0]), abs(t[1]), abs(t[2]), abs(t[3]), abs(t[4]), abs(t[5]), abs(t[6]),
              abs(t[7]), abs(t[8]), 1e-300)
    k = 1.0 / big
    return (t[0] * k, t[1] * k, t[2] * k, t[3] * k, t[4] * k, t[5] * k, t[6] * k, t[7] * k,
            t[8] * k)


@njit
def _level_face(e, ne, nne, pe, he_edge, edge_he0, face_w, mu0, mu1, aL, aR, rvP, rvF):
    """Face tuple and ``(muV, muP, vP, vF)`` of spoke ``e`` from this level's rules (``S_0``)."""
    ed = he_edge[e]
    if edge_he0[ed] == e:
        mv, mp, ao, at = mu0[ed], mu1[ed], aL[ed], aR[ed]
    else:
        mv, mp, ao, at = mu1[ed], mu0[ed], aR[ed], aL[ed]
    return (face_w[e], face_w[ne], face_w[nne], face_w[pe], ao, at), (mv, mp, rvP[e], rvF[e])


@njit
def _quad_ring_limits(vs, r_off, r_he, nxt, prv, tip, fi, he_edge, edge_he0, dh, face_w, mu0,
                      mu1, aL, aR, self_w, rvP, rvF, st, so, valence, bd, tolerance, start, idx,
                      v0, v1, v2, status):
    """Limit rows of the interior valence-4 vertices ``vs`` (see the module docstring), written
    at ``start[v]`` over ``[V, P_0..P_3, Q_0..Q_3]``: the exact tensor-product limit where the
    net is one, else ``l S_K .. S_1 S_0`` (:func:`_refined_functionals`) with ``K`` from this
    ring's own non-stationarity. Rings with a zero interval are left (``status[v]`` 1) to the
    numpy rules (their eps-limits)."""
    log4 = np.log(4.0)
    for i in range(len(vs)):
        v = vs[i]
        base = r_off[v]
        E = (r_he[base], r_he[base + 1], r_he[base + 2], r_he[base + 3])
        N1 = (nxt[E[0]], nxt[E[1]], nxt[E[2]], nxt[E[3]])
        N2 = (nxt[N1[0]], nxt[N1[1]], nxt[N1[2]], nxt[N1[3]])
        h = (dh[E[0]], dh[E[1]], dh[E[2]], dh[E[3]])
        a = (dh[N1[0]], dh[N1[1]], dh[N1[2]], dh[N1[3]])
        b = (dh[N2[0]], dh[N2[1]], dh[N2[2]], dh[N2[3]])
        s = start[v]
        idx[s] = v
        for j in range(4):
            idx[s + 1 + j] = tip[E[j]]
            idx[s + 5 + j] = fi[N2[j]]
        scale = max(h[0], h[1], h[2], h[3], a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3],
                    1e-300)
        zero = not (min(h[0], h[1], h[2], h[3], a[0], a[1], a[2], a[3], b[0], b[1], b[2],
                        b[3]) > 0)
        dev = max(abs(a[0] - h[1]) + abs(b[0] - h[0]), abs(a[1] - h[2]) + abs(b[1] - h[1]),
                  abs(a[2] - h[3]) + abs(b[2] - h[2]), abs(a[3] - h[0]) + abs(b[3] - h[3]))
        # the exact tensor product: equal opposite sides, regular neighbours, matching beyond
        F0 = F1 = F2 = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        tensor = dev <= 2e-12 * scale
        if tensor:
            c = (0.5 * st[E[0]], 0.5 * st[E[1]], 0.5 * st[E[2]], 0.5 * st[E[3]])
            tl = 1e-12 * max(scale, abs(c[0]), abs(c[1]), abs(c[2]), abs(c[3]))
            for j in range(4):
                j1 = (j + 1) % 4
                P, Q = tip[E[j]], fi[N2[j]]
                if valence[P] != 4 or valence[Q] != 4 or bd[P] or bd[Q] \
                        or abs(a[j] - h[j1]) > tl or abs(b[j] - h[j]) > tl \
                        or abs(0.5 * st[N1[j]] - c[j1]) > tl or abs(0.5 * so[N2[j]] - c[j]) > tl:
                    tensor = False
                    break
            if tensor:
                F0, F1, F2 = _tensor_rows(c, h)
        if not tensor and zero:
            status[v] = 1
            for t in range(9):
                v0[s + t] = 0.0
                v1[s + t] = 0.0
                v2[s + t] = 0.0
            continue
        if not tensor:
            dev /= scale
            K = 0
            if dev > tolerance:
                K = int(min(40.0, np.ceil(np.log(dev / tolerance) / log4)))
            F0, F1, F2 = _tensor_rows(h, h)                      # the stationary ring
            sV, muV, muP, vc, vP, vF = _vertex4(h)
            for k in range(K, 0, -1):
                f = 0.5 ** k
                ak = (h[1] + (a[0] - h[1]) * f, h[2] + (a[1] - h[2]) * f,
                      h[3] + (a[2] - h[3]) * f, h[0] + (a[3] - h[0]) * f)
                bk = (h[0] + (b[0] - h[0]) * f, h[1] + (b[1] - h[1]) * f,
                      h[2] + (b[2] - h[2]) * f, h[3] + (b[3] - h[3]) * f)
                f0, f1, f2, f3 = _faces4(h, ak, bk, sV)
                F0 = _apply9(F0, f0, f1, f2, f3, muV, muP, vc, vP, vF)
                F1 = _apply9(F1, f0, f1, f2, f3, muV, muP, vc, vP, vF)
                F2 = _apply9(F2, f0, f1, f2, f3, muV, muP, vc, vP, vF)
                if k % 4 == 0:
                    F1, F2 = _keep9(F0, F1), _keep9(F0, F2)
            # this level's own rules (S_0)
            f0, c0 = _level_face(E[0], N1[0], N2[0], prv[E[0]], he_edge, edge_he0, face_w, mu0,
                                 mu1, aL, aR, rvP, rvF)
            f1, c1 = _level_face(E[1], N1[1], N2[1], prv[E[1]], he_edge, edge_he0, face_w, mu0,
                                 mu1, aL, aR, rvP, rvF)
            f2, c2 = _level_face(E[2], N1[2], N2[2], prv[E[2]], he_edge, edge_he0, face_w, mu0,
                                 mu1, aL, aR, rvP, rvF)
            f3, c3 = _level_face(E[3], N1[3], N2[3], prv[E[3]], he_edge, edge_he0, face_w, mu0,
                                 mu1, aL, aR, rvP, rvF)
            muV = (c0[0], c1[0], c2[0], c3[0])
            muP = (c0[1], c1[1], c2[1], c3[1])
            vP = (c0[2], c1[2], c2[2], c3[2])
            vF = (c0[3], c1[3], c2[3], c3[3])
            vc = self_w[v]
            F0 = _apply9(F0, f0, f1, f2, f3, muV, muP, vc, vP, vF)
            F1 = _apply9(F1, f0, f1, f2, f3, muV, muP, vc, vP, vF)
            F2 = _apply9(F2, f0, f1, f2, f3, muV, muP, vc, vP, vF)
            F1, F2 = _keep9(F0, F1), _keep9(F0, F2)
        for t in range(9):
            v0[s + t] = F0[t]
            v1[s + t] = F1[t]
            v2[s + t] = F2[t]


def _emit(trip, rows, cols, vectors):
    for k, vec in enumerate(vectors):
        trip[k][0].append(np.broadcast_to(rows, cols.shape).ravel())
        trip[k][1].append(cols.ravel())
        trip[k][2].append(vec.ravel())


def _boundary_limits(t, r, corner, trip):
    """Boundary vertices: the 1-D limit along the loop; across, the uniform boundary tangent."""
    bv = np.flatnonzero(t.boundary_vertex_mask)
    if not len(bv):
        return
    nxt, tip, fi = t.he_next, t.he_tip, t.face_indices
    dh = r.dh
    s, p = r.out_he[bv], r.in_he[bv]
    a, b = fi[p], tip[s]
    d_p, d = dh[p], dh[s]
    d_pp = np.where(corner[a], d_p, dh[r.in_he[a]])
    d_n = np.where(corner[b], d, dh[r.out_he[b]])
    (l0, l1, l2), (t0, t1, t2) = curve_limit_weights(d_pp, d_p, d, d_n)
    pin = corner[bv]
    cols3 = np.stack([a, bv, b], 1)
    L = np.where(pin[:, None], [0.0, 1.0, 0.0], np.stack([l0, l1, l2], 1))
    T1 = np.where(pin[:, None], [0.0, -1.0, 1.0], np.stack([t0, t1, t2], 1))
    # across. Two faces (regular): the tensor product, the boundary row being interpolated
    # across (mirrored phantom row and intervals): Lu(inner row) - Lu(boundary row), with Lu the
    # curve's limit weights. Otherwise the uniform boundary tangent (Catmull-Clark's):
    # sum 4 sin(q th) P_q + (sin(q th) + sin((q+1) th)) Q_q - W (P_a + 4 V + P_b) / 6.
    r_off, r_he = t.vertex_rings()
    m = np.diff(r_off)[bv]
    owner = np.repeat(np.arange(len(bv)), m)
    q = (np.arange(m.sum()) - np.repeat(np.cumsum(m) - m, m)).astype(float)
    R = r_he[np.repeat(r_off[bv], m) + q.astype(np.int64)]
    th = np.pi / m[owner]
    ws = np.where(q > 0, 4.0 * np.sin(q * th), 0.0)
    wc = np.sin(q * th) + np.sin((q + 1) * th)
    W = np.bincount(owner, weights=ws + wc, minlength=len(bv))
    T2_3 = -W[:, None] * np.array([1.0, 4.0, 1.0]) / 6.0
    two, one = (m == 2)[owner], (m == 1)[owner]
    ws = np.where(two, np.where(q == 1, l1[owner], 0.0), ws)
    wc = np.where(two, np.where(q == 0, l2[owner], l0[owner]), np.where(one, 1.0, wc))
    T2_3 = np.where((m <= 2)[:, None], -L, T2_3)
    # corners: along the two boundary edges
    T2_3 = np.where(pin[:, None], [1.0, -1.0, 0.0], T2_3)
    _emit(trip, bv[:, None], cols3, (L, T1, T2_3))
    keep = ~pin[owner]
    rows = bv[owner][keep]
    trip[2][0] += [rows, rows]
    trip[2][1] += [tip[R][keep], fi[nxt[nxt[R]]][keep]]
    trip[2][2] += [ws[keep], wc[keep]]


def _ring_roll(x, s):
    """``x[..., j + s]`` (cyclic in the last axis)."""
    n = x.shape[-1]
    return np.take(x, (np.arange(n) + s) % n, axis=-1)


def _rsum(x):
    """Sum over the last axis."""
    return x @ np.ones(x.shape[-1])


def _local_vertex(h):
    """The parts of the 1-ring rules that depend on the spokes ``h`` only (N, n): the M weights
    of the spokes, the vertex rule."""
    n = h.shape[1]
    R = _ring_roll
    sV = R(h, 2) + R(h, -2)
    h1, hm1 = R(h, 1), R(h, -1)
    den = 4.0 * h + sV                      # 2 d + sigma_V + sigma_P, sigma_P = 2 h
    muV, muP = _div(3.0 * h, den, 0.5), _div(h + sV, den, 0.5)
    mw = 0.5 * (hm1 + h1) * sV
    fv = hm1 * R(h, 2)
    total = _rsum(mw + fv)
    flat = np.flatnonzero(total <= 0)
    if len(flat):
        owner = np.repeat(np.arange(len(flat)), n)
        hs = h[flat]
        m2, f2, _ = _eps_vertex_weights(owner, R(hs, -1).ravel(), R(hs, 1).ravel(),
                                        R(hs, -2).ravel(), R(hs, 2).ravel(), hs.ravel(),
                                        len(flat))
        mw[flat], fv[flat] = m2.reshape(-1, n), f2.reshape(-1, n)
        total = _rsum(mw + fv)
    coef = _div(3.0, n * total)[:, None]
    cM = coef * mw
    vc = np.where(total > 0, (n - 3.0) / n + _rsum(cM * muV), 1.0)
    return sV, h1, hm1, muV, muP, vc, cM * muP, coef * fv


def _local_coefficients(h, a, b, vertex=None):
    """Weights of the 1-ring rules of V when its neighbours are regular and stationary
    (``c = h``, ``o_a = a``, ``o_b = b``: every level after the first), from the spokes ``h``,
    the 1-ring face sides ``a_j = |P_j Q_j|``, ``b_j = |Q_j P_{j+1}|``; (N, n) arrays.
    ``vertex``: :func:`_local_vertex` of ``h`` when known."""
    sV, h1, hm1, muV, muP, vc, vP, vF = _local_vertex(h) if vertex is None else vertex
    N, n = h.shape
    h, a, b, sV = (np.ascontiguousarray(x, dtype=float) for x in (h, a, b, sV))
    fw = np.empty((N, n, 4))
    a_own, a_twin = np.empty((N, n)), np.empty((N, n))
    flat = np.zeros((N, n), dtype=np.bool_)
    _ring_face_weights(h, a, b, sV, False, fw, _NO_AB, _NO_AB, a_own, a_twin, flat)
    rows = np.flatnonzero(flat.any(axis=1))
    if len(rows):                        # zero intervals: the eps-limit of the face weights
        A, B = np.empty((len(rows), n, 4)), np.empty((len(rows), n, 4))
        _ring_face_weights(h[rows], a[rows], b[rows], sV[rows], True, fw[rows], A, B,
                           a_own[rows], a_twin[rows], flat[rows])
        sub = flat[rows]
        w = _eps_face_weights(A[sub], B[sub])
        fw[rows[np.nonzero(sub)[0]], np.nonzero(sub)[1]] = _div(w, _rsum(w)[:, None], 0.25)
    return fw, muV, muP, a_own, a_twin, vc, vP, vF


_NO_AB = np.zeros((0, 0, 4))


@njit
def _ring_face_weights(h, a, b, sV, sides, fw, A, B, a_own, a_twin, flat):
    """Face-point weights ``A_i B_i / sum`` (eq. 3.18) of the ring's faces and the edge points'
    ``a`` weights (eq. 3.21), from the spokes ``h``, the sides ``a, b`` and ``sigma_V = sV``
    (face j: sides V->P_j, P_j->Q_j, Q_j->P_{j+1}, P_{j+1}->V; ``so`` / ``st`` the sigmas at
    their origins / tips). Faces whose weights all vanish are marked in ``flat``; with
    ``sides`` their ``A, B`` are written instead (for the eps-limit)."""
    N, n = h.shape
    for r in range(N):
        for j in range(n):
            j1 = j + 1 if j + 1 < n else 0
            jm = j - 1 if j > 0 else n - 1
            dd = (h[r, j], a[r, j], b[r, j], h[r, j1])
            so = (sV[r, j], 2.0 * b[r, jm], 2.0 * b[r, j], 2.0 * h[r, j1])
            st = (2.0 * h[r, j], 2.0 * a[r, j], 2.0 * a[r, j1], sV[r, j1])
            go = (dd[0] + so[0], dd[1] + so[1], dd[2] + so[2], dd[3] + so[3])
            gt = (dd[0] + st[0], dd[1] + st[1], dd[2] + st[2], dd[3] + st[3])
            W = 0.0
            for i in range(4):
                Ai = gt[i] + go[(i + 2) % 4]
                Bi = go[(i + 3) % 4] + gt[(i + 1) % 4]
                if sides:
                    A[r, j, i] = Ai
                    B[r, j, i] = Bi
                fw[r, j, i] = Ai * Bi
                W += Ai * Bi
            if W > 0:
                for i in range(4):
                    fw[r, j, i] /= W
            else:
                flat[r, j] = True
                for i in range(4):
                    fw[r, j, i] = 0.25
            s_own = h[r, j1] + a[r, j]
            s_twin = h[r, jm] + b[r, jm]
            S = 2.0 * (s_own + s_twin)
            a_own[r, j] = s_twin / S if S > 0 else 0.0
            a_twin[r, j] = s_own / S if S > 0 else 0.0


def _left_apply(vec, co):
    """Row vectors ``vec`` (N, 2n+1), or (k, N, 2n+1), times the ring matrices given by the
    coefficients ``co`` (of :func:`_local_coefficients`), by :func:`_left_apply_kernel`."""
    fw, muV, muP, a_own, a_twin, vc, vP, vF = co
    N, n = np.shape(muV)
    v = np.ascontiguousarray(vec, dtype=float)
    v3 = v.reshape(-1, N, 2 * n + 1)
    out = np.empty_like(v3)

    def c(x, *shape):
        return np.ascontiguousarray(np.broadcast_to(x, shape), dtype=float)

    _left_apply_kernel(v3, c(fw, N, n, 4), c(muV, N, n), c(muP, N, n), c(a_own, N, n),
                       c(a_twin, N, n), c(vc, N), c(vP, N, n), c(vF, N, n), out)
    return out.reshape(v.shape)


@njit
def _left_apply_kernel(vec, fw, muV, muP, a_own, a_twin, vc, vP, vF, out):
    """Per ring (rows V', E_j, F_j of its matrix over V, P_j, Q_j): with
    ``g_j = l_V vF_j + l_Ej a_own_j + l_E(j+1) a_twin_(j+1) + l_Fj`` (face point j) and
    ``o_j = l_Ej (1 - a_own_j - a_twin_j)`` (midpoint part of edge point j):
    ``V: l_V vc + sum o_j muV_j + g_j fw_j0``, ``P_j: l_V vP_j + o_j muP_j + g_j fw_j1 +
    g_(j-1) fw_(j-1)3``, ``Q_j: g_j fw_j2``."""
    K, N, m = vec.shape
    n = (m - 1) // 2
    g = np.empty(n)
    one = np.empty(n)
    for k in range(K):
        for r in range(N):
            lV = vec[k, r, 0]
            acc = lV * vc[r]
            for j in range(n):
                j1 = j + 1 if j + 1 < n else 0
                lE = vec[k, r, 1 + j]
                g[j] = (lV * vF[r, j] + lE * a_own[r, j] + vec[k, r, 1 + j1] * a_twin[r, j1]
                        + vec[k, r, 1 + n + j])
                one[j] = lE * (1.0 - a_own[r, j] - a_twin[r, j])
            s1 = 0.0
            s2 = 0.0
            for j in range(n):
                s1 += one[j] * muV[r, j]
                s2 += g[j] * fw[r, j, 0]
            out[k, r, 0] = acc + s1 + s2
            for j in range(n):
                jm = j - 1 if j > 0 else n - 1
                out[k, r, 1 + j] = (lV * vP[r, j] + one[j] * muP[r, j] + g[j] * fw[r, j, 1]
                                    + g[jm] * fw[r, jm, 3])
                out[k, r, 1 + n + j] = g[j] * fw[r, j, 2]


def _ring_matrix(co):
    """Dense (N, 2n+1, 2n+1) ring matrices (rows V', E_j, F_j over columns V, P_j, Q_j)."""
    n = co[1].shape[1]
    N, m = len(co[1]), 2 * n + 1
    eye = np.broadcast_to(np.eye(m), (N, m, m))
    return np.stack([_left_apply(np.ascontiguousarray(eye[:, i]), co) for i in range(m)], 1)


def _tensor_ring(u, v):
    """(N, 9) weights on ``[V, P_0..P_3, Q_0..Q_3]`` of the product of the 1-D weights ``u``
    (of ``P_2, V, P_0``) and ``v`` (of ``P_3, V, P_1``)."""
    um, u0, up = u
    vm, v0, vp = v
    return np.stack([u0 * v0, up * v0, u0 * vp, um * v0, u0 * vm,
                     up * vp, um * vp, um * vm, up * vm], axis=1)


def _tensor_limit(c, h):
    """Limit point and tangents of a tensor-product vertex: spokes ``h`` (N, 4), the intervals
    ``c`` beyond the ring (N, 4, outward from ``P_j``)."""
    Lu, Tu = curve_limit_weights(c[:, 2], h[:, 2], h[:, 0], c[:, 0])
    Lv, Tv = curve_limit_weights(c[:, 3], h[:, 3], h[:, 1], c[:, 1])
    return _tensor_ring(Lu, Lv), _tensor_ring(Tu, Lv), _tensor_ring(Lu, Tv)


def _planar_ring(n):
    """A regular planar layout of the ring ``[V, P_j, Q_j]`` (for orienting tangents)."""
    ang = 2 * np.pi * np.arange(n) / n
    P = np.stack([np.cos(ang), np.sin(ang)], 1)
    Q = np.sqrt(2.0) * np.stack([np.cos(ang + np.pi / n), np.sin(ang + np.pi / n)], 1)
    return np.vstack([[0.0, 0.0], P, Q])


def _stationary_functionals(h):
    """Limit and tangent functionals of the stationary ring matrix of spokes ``h`` (N, n)."""
    N, n = h.shape
    if n == 4:
        return _tensor_limit(h, h)
    S = _ring_matrix(_local_coefficients(h, _ring_roll(h, 1), h))
    P = S.copy()
    for _ in range(14):
        P = P @ P
    L = P[:, 0, :]
    w, vl = np.linalg.eig(np.transpose(S, (0, 2, 1)))
    order = np.argsort(-np.abs(w), axis=1)
    # drop the eigenvalue 1 (largest modulus), keep the next two
    i2, i3 = order[:, 1], order[:, 2]
    ar = np.arange(N)
    v2, v3 = vl[ar, :, i2], vl[ar, :, i3]
    cplx = np.abs(w[ar, i2].imag) > 1e-12
    T1 = np.real(v2)
    T2 = np.where(cplx[:, None], np.imag(v2), np.real(v3))
    X = _planar_ring(n)
    a, b = T1 @ X, T2 @ X
    z = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    T2 = np.where((z < 0)[:, None], -T2, T2)
    # degenerate spectra: the uniform Catmull-Clark tangents instead
    bad = ~(np.abs(z) > 1e-9 * (np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1) + 1e-300))
    if bad.any():
        ang = 2 * np.pi * np.arange(n) / n
        c1 = np.concatenate([[0.0], 4 * np.cos(ang), np.cos(ang) + np.roll(np.cos(ang), -1)])
        c2 = np.concatenate([[0.0], 4 * np.sin(ang), np.sin(ang) + np.roll(np.sin(ang), -1)])
        T1[bad], T2[bad] = c1, c2
    return L, T1, T2


def _interior_limits(t, r, vs, n, r_off, r_he, trip):
    """Limit rows of interior vertices ``vs`` of valence ``n`` (see the module docstring)."""
    nxt, prv, tip, fi = t.he_next, t.he_prev, t.he_tip, t.face_indices
    pos = r_off[vs][:, None] + np.arange(n)
    R = r_he[pos]                                           # spokes, ccw
    nR, nnR = nxt[R], nxt[nxt[R]]
    cols = np.concatenate([vs[:, None], tip[R], fi[nnR]], axis=1)
    dh = r.dh
    h, a, b = dh[R], dh[nR], dh[nnR]
    # level-0 ring coefficients, gathered from this level's rules
    fw = np.stack([r.face_w[R], r.face_w[nR], r.face_w[nnR], r.face_w[prv[R]]], axis=-1)
    muV, muP, a_own, a_twin = r.spoke_coefficients(R)
    co0 = (fw, muV, muP, a_own, a_twin, r.self_w[vs], r.vP[R], r.vF[R])
    N = len(vs)
    scale = np.maximum(np.maximum(h.max(axis=1), np.maximum(a.max(axis=1), b.max(axis=1))),
                       1e-300)
    h1 = _ring_roll(h, 1)
    dev = (np.abs(a - h1) + np.abs(b - h)).max(axis=1) / scale
    # exact tensor-product vertices
    tensor = np.zeros(N, dtype=bool)
    if n == 4:
        bdm = t.boundary_vertex_mask
        val = t.valence
        P, Q = tip[R], fi[nnR]
        c = r.st[R] / 2.0
        oa, ob = r.st[nR] / 2.0, r.so[nnR] / 2.0
        tol = 1e-12 * np.maximum(scale, np.abs(c).max(axis=1))[:, None]
        tensor = ((val[P] == 4) & (val[Q] == 4) & ~bdm[P] & ~bdm[Q]).all(axis=1)
        tensor &= (np.abs(a - h1) <= tol).all(1) & (np.abs(b - h) <= tol).all(1)
        tensor &= (np.abs(oa - _ring_roll(c, 1)) <= tol).all(1) & (np.abs(ob - c) <= tol).all(1)
        if tensor.any():
            _emit(trip, vs[tensor][:, None], cols[tensor], _tensor_limit(c[tensor], h[tensor]))
    rest = ~tensor
    # the remaining non-stationarity decays like 4^-K, or only like 2^-K next to zero intervals
    zero = ((h == 0) | (a == 0) | (b == 0)).any(axis=1)
    for group, base in ((rest & ~zero, 4.0), (rest & zero, 2.0)):
        sel = np.flatnonzero(group)
        if not len(sel):
            continue
        dmax = dev[sel].max()
        K = 0 if dmax <= LIMIT_TOLERANCE else int(min(40.0, np.ceil(
            np.log(dmax / LIMIT_TOLERANCE) / np.log(base))))
        _emit(trip, vs[sel][:, None], cols[sel],
              _refined_functionals(h[sel], a[sel], b[sel], tuple(x[sel] for x in co0), K))


def _refined_functionals(h, a, b, co0, K):
    """``l S_K ... S_1 S_0`` for the limit and tangent functionals ``l`` of the stationary ring."""
    F = np.stack(_stationary_functionals(h), axis=0)            # (3, N, 2n+1)
    h1 = _ring_roll(h, 1)
    vertex = _local_vertex(h) if K else None
    for k in range(K, 0, -1):
        f = 0.5 ** k
        F = _left_apply(F, _local_coefficients(h, h1 + (a - h1) * f, h + (b - h) * f, vertex))
        if k % 4 == 0:
            _keep_tangents(F)
    F = _left_apply(F, co0)
    _keep_tangents(F)
    return [F[0], F[1], F[2]]


def _keep_tangents(F):
    """Keep the tangent functionals ``F[1:]`` (which shrink by the subdominant eigenvalue each
    level) free of the limit mode and of unit size: rounding would otherwise grow their row sums
    (exactly 0) relative to them like ``2^K``."""
    F[1:] -= _rsum(F[1:])[..., None] * F[0][None]
    F[1:] /= np.maximum(np.abs(F[1:]).max(axis=-1, keepdims=True), 1e-300)
