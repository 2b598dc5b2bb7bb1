"""Quadratic NURSS: non-uniform Doo-Sabin (thesis 3.3.3, eqs. 3.13-3.16, fig. 3.21; SPEC §4).

One knot interval per (vertex, incident edge): ``d_ij`` is stored at vertex i for edge ij
(``Cage.resolved_knots``: ``[e, 0]`` at ``edge_vertices[e, 0]``). Topology and point order are
Doo-Sabin's (:func:`..topology.refine_dual`): one new point per old corner, then ``B0, B1`` per
boundary half-edge.

- New point of corner i of an n-gon (3.13, 3.14), ``c_k = d_{k-1,k} d_{k+1,k}`` (the intervals that
  enter corner k from its neighbours in the face), ``V = sum c_k P_k / sum c_k``::

      P_i' = (V + P_i)/2 + (c_{i+2} + c_{i-2}) (-n P_i + sum_j (1 + 2 cos(2 pi (i-j)/n)) P_j)
                           / (8 sum c_k)

  A face whose ``sum c_k`` is 0 takes the uniform Doo-Sabin mask (thesis 4.1.2).
- New intervals at the new point of corner i (3.15 ``halve``, the default; 3.16 ``average``):
  the F-face edge to ``P_{i+1}'`` gets ``d_{i,i+1}/2``, the one to ``P_{i-1}'`` gets
  ``d_{i,i-1}/2`` (both options); the edge crossing ``e- = (i, i-1)`` gets ``d_{i,i+1}/2``
  (``halve``) or ``(d(e+) + d(e-'))/4`` (``average``), the edge crossing ``e+ = (i, i+1)`` gets
  ``d_{i,i-1}/2`` or ``(d(e-) + d(e+'))/4``; ``e+'``, ``e-'`` the spokes of ``P_i`` next to
  ``e+``, ``e-`` away from the face, all intervals those stored at ``P_i``. Where ``e+'`` or
  ``e-'`` does not exist (a boundary) ``average`` uses the ``halve`` value.
- Boundaries (not in the thesis): Doo-Sabin's boundary E-faces, with the 1-D non-uniform
  quadratic rule of SPEC §1 along each boundary edge ``u -> w`` with its two intervals
  ``d_u = d_uw``, ``d_w = d_wu``::

      B0 = ((d_u + 2 d_w) u + d_u w) / (2 (d_u + d_w)),   B1 = (d_w u + (2 d_u + d_w) w) / (...)

  (Chaikin's 3/4, 1/4 when equal, and at 0/0). ``B0`` carries ``d_u/2`` and ``B1`` ``d_w/2`` on
  both their boundary edges, and the value of their face corner on the edge into the surface, so
  from the first level on every boundary point has one interval: the boundary is the non-uniform
  quadratic B-spline of its polygon.

Limit masks (:meth:`NurssQuadratic.limit_masks`): the limit of an interior vertex is the point its
V-face one level down converges to. That face is refined by its own corners only (it becomes an
F-face, and F-faces keep their intervals up to a factor 1/2, so its matrix ``W`` of eq. 3.13 is the
same at every level): the limit is ``l W^k`` for the left eigenvector ``l`` of eigenvalue 1, exact.
For a quad V-face whose ``c_k`` factor as a tensor product (``c_0 c_2 = c_1 c_3``: every valence-4
vertex under ``halve``, and ``average`` even makes them equal) ``W`` is the tensor product of two
1-D quadratic rules: ``l = c / sum c`` and the tangents are the two 1-D derivative rules, in
closed form; otherwise ``l`` is the row of ``W^(2^14)`` and the tangents are ``W``'s subdominant left
eigenvectors (oriented counter-clockwise). Boundary vertices: the exact 1-D limit point and
tangent of the boundary curve; across it, towards the mean of the vertex's new corners.
"""

import numpy as np
import scipy.sparse as sp

from ..cage import Cage
from ..errors import CageError
from ..stencils import Step, coo
from ..topology import refine_dual
from . import register
from .base import Subdivider
from .doo_sabin import corner_weights

KNOT_UPDATES = ("halve", "average")


def _div(num, den, fallback=0.0):
    ok = den > 0
    return np.where(ok, num / np.where(ok, den, 1.0), fallback)


# ---- 1-D rule (SPEC §1) ----------------------------------------------------------------------
def curve_edge_weights(d_u, d_w):
    """The two new points of edge ``u -> w`` (intervals ``d_u`` at u, ``d_w`` at w): weights
    ``(Q0 at u, Q0 at w, Q1 at u, Q1 at w)``; Chaikin at 0/0."""
    den = 2.0 * (d_u + d_w)
    return (_div(d_u + 2.0 * d_w, den, 0.75), _div(d_u, den, 0.25),
            _div(d_w, den, 0.25), _div(2.0 * d_u + d_w, den, 0.75))


def refine_closed_curve(points, intervals):
    """One step of the non-uniform quadratic rule on a closed polygon (``intervals[i]`` of
    control point i): ``(points [Q_0, Q_1, ...], intervals)``, ``Q_{2i}, Q_{2i+1}`` on edge
    ``P_i P_{i+1}``."""
    P = np.asarray(points, dtype=float)
    d = np.asarray(intervals, dtype=float)
    dn = np.roll(d, -1)
    a, b, c, e = curve_edge_weights(d, dn)
    Pn = np.roll(P, -1, axis=0)
    out = np.empty((2 * len(P),) + P.shape[1:])
    out[0::2] = a[:, None] * P + b[:, None] * Pn
    out[1::2] = c[:, None] * P + e[:, None] * Pn
    new = np.empty(2 * len(d))
    new[0::2], new[1::2] = d / 2.0, dn / 2.0
    return out, new


# ---- the surface rules -----------------------------------------------------------------------
def directed_intervals(t, K):
    """``(at_origin, at_tip)`` per half-edge: the interval stored at its origin / its tip for its
    edge, from the (n_e, 2) resolved knots ``K``."""
    nh = t.n_halfedges
    a, b = t.edge_he[:, 0], t.edge_he[:, 1]
    ko, kt = np.empty(nh), np.empty(nh)
    ko[a], kt[a] = K[:, 0], K[:, 1]
    inner = b >= 0
    if inner.all():
        ko[b], kt[b] = K[:, 1], K[:, 0]
    else:
        ko[b[inner]], kt[b[inner]] = K[inner, 1], K[inner, 0]
    return ko, kt


def corner_products(t, ko, kt):
    """``c_k = d_{k-1,k} d_{k+1,k}`` of every corner (eq. 3.14)."""
    return ko[t.he_prev] * kt


_H = {}


def _cos_table(n):
    """``1 + 2 cos(2 pi (i - j) / n) - n delta_ij`` (eq. 3.13)."""
    if n not in _H:
        d = np.subtract.outer(np.arange(n), np.arange(n))
        _H[n] = 1.0 + 2.0 * np.cos(2.0 * np.pi * d / n) - n * np.eye(n)
    return _H[n]


def face_weights(cf):
    """(f, n, n) new-point weights ``W[f, i, j]`` of faces with corner products ``cf`` (f, n)
    (eqs. 3.13-3.14); the uniform Doo-Sabin mask where ``sum c = 0``."""
    f, n = cf.shape
    C = cf.sum(axis=1)
    ok = C > 0
    a = cf * (0.5 / np.where(ok, C, 1.0))[:, None]          # c_j / (2 sum c)
    if n == 4:
        # 1 + 2 cos(pi (i - j) / 2) - 4 delta_ij = -s_i s_j, s = (1, -1, 1, -1); c_{i+2} + c_{i-2}
        # = 2 c_{i+2}: W = I/2 + (c_j / 2 - c_{i+2} s_i s_j / 4) / sum c
        g = 0.5 * a[:, [2, 3, 0, 1]]
        g[:, 1::2] *= -1.0                                   # g_i = s_i c_{i+2} / (4 sum c)
        W = np.empty((f, 4, 4))
        np.subtract(a[:, None, 0::2], g[:, :, None], out=W[:, :, 0::2])
        np.add(a[:, None, 1::2], g[:, :, None], out=W[:, :, 1::2])
    else:
        k = np.arange(n)
        g = 0.25 * (a[:, (k + 2) % n] + a[:, (k - 2) % n])
        W = np.empty((f, n, n))
        np.multiply(g[:, :, None], _cos_table(n)[None], out=W)
        W += a[:, None, :]
    W.reshape(f, n * n)[:, ::n + 1] += 0.5              # W is C-contiguous: a view
    if not ok.all():
        W[~ok] = corner_weights(n)
    return W


def new_point_matrix(t, c, boundary=None, boundary_weights=None, n_rows=None):
    """CSR matrix of the new point of every corner (rows ``h``) and, when given, the two points
    of every boundary half-edge (rows ``n_h + 2k``, ``+1``; ``boundary_weights`` (n_b, 4) as
    from :func:`curve_edge_weights`). Rows of a face are contiguous, built straight in order."""
    sizes = t.face_sizes
    nh = t.n_halfedges
    nb = 0 if boundary is None else len(boundary)
    n_rows = nh + 2 * nb if n_rows is None else n_rows
    per_face = sizes.astype(np.int64) ** 2
    f_start = np.zeros(t.n_faces + 1, dtype=np.int64)
    np.cumsum(per_face, out=f_start[1:])
    nnz = int(f_start[-1]) + 4 * nb
    idx = np.empty(nnz, dtype=np.int32)
    val = np.empty(nnz)
    for n in np.unique(sizes):
        n = int(n)
        if t.is_quad:
            he = np.arange(nh).reshape(-1, 4)
            val[:16 * t.n_faces] = face_weights(c.reshape(-1, 4)).ravel()
            idx[:16 * t.n_faces] = np.repeat(t.face_indices.reshape(-1, 1, 4), 4, axis=1).ravel()
            continue
        faces = np.flatnonzero(sizes == n)
        he = t.face_offsets[faces][:, None] + np.arange(n)[None, :]
        slot = (f_start[faces][:, None] + np.arange(n * n)[None, :])
        val[slot] = face_weights(c[he]).reshape(-1, n * n)
        idx[slot] = np.tile(t.face_indices[he], (1, n))
    he_face = t.he_face
    i = np.arange(nh) - t.face_offsets[he_face]
    indptr = np.empty(n_rows + 1, dtype=np.int64)
    indptr[:nh] = f_start[he_face] + i * sizes[he_face]
    b0 = int(f_start[-1])
    if nb:
        u, w = t.face_indices[boundary], t.he_tip[boundary]
        idx[b0:] = np.stack([u, w, u, w], axis=1).ravel()
        val[b0:] = np.stack(boundary_weights, axis=1).ravel()
        indptr[nh:nh + 2 * nb] = b0 + 2 * np.arange(2 * nb)
    indptr[nh + 2 * nb:] = nnz
    return sp.csr_matrix((val, idx, indptr), shape=(n_rows, t.n_vertices))


def new_point_step(t, c, boundary, boundary_weights, n_rows):
    """The level's :class:`Step` ``P' = B @ [P; A @ P]``, with the same points as
    :func:`new_point_matrix` but laid out without sorting or scattering for quads.

    A quad's new points (eq. 3.13) are ``P_i' = P_i / 2 + V_f - u_i D_f``, with
    ``V_f = sum a_j P_j`` (``a_j = c_j / (2 sum c)``), ``D_f = sum s_j P_j`` (``s = +1, -1, +1,
    -1``) and ``u_i = s_i a_{i+2} / 2``: two rows of ``A`` per quad and three entries per corner in
    ``B``. The corners of other faces get one row of ``A`` each (their eq. 3.13 row without its
    diagonal) and ``B`` rows ``[P_i: W_ii, that row: 1, P_i: 0]``, so every corner row has three
    entries; then the two points of each boundary half-edge."""
    nv, nh, nf = t.n_vertices, t.n_halfedges, t.n_faces
    fi, sizes, he_face = t.face_indices, t.face_sizes, t.he_face
    nb = len(boundary)
    if t.is_quad:
        c4 = c.reshape(-1, 4)
        C = c4[:, 0] + c4[:, 1] + c4[:, 2] + c4[:, 3]
        ok = C > 0
        a4 = c4 * (0.5 / np.where(ok, C, 1.0))[:, None]
        if not ok.all():
            a4[~ok] = 0.125                                   # Doo-Sabin: 9, 3, 3, 1 / 16
        a = a4.ravel()
        u = 0.5 * a4[:, [2, 3, 0, 1]]
        u[:, 1::2] *= -1.0
        u = u.ravel()
        quad_he = None
        qcol = nv + 2 * (np.arange(nh, dtype=np.int64) >> 2)
        n_quad = nf
    else:
        C = np.add.reduceat(c, t.face_offsets[:-1])
        ok = C > 0
        a = c * (0.5 / np.where(ok, C, 1.0))[he_face]
        quad = sizes == 4
        uni = (~ok & quad)[he_face]
        a[uni] = 0.125
        pos = np.arange(nh) - t.face_offsets[he_face]
        nn = t.he_next[t.he_next]
        u = 0.5 * a[nn] * (1.0 - 2.0 * (pos & 1))
        qrank = np.cumsum(quad) - 1
        qcol = nv + 2 * qrank[he_face].astype(np.int64)
        n_quad = int(quad.sum())
        quad_he = np.flatnonzero(quad[he_face])
    # ---- B: three entries per corner row, then two per boundary point
    n_other = 0 if quad_he is None else nh - len(quad_he)
    n_aux = 2 * n_quad + n_other
    big = max(3 * nh + 4 * nb, nv + n_aux) >= 2 ** 31 - 1
    itype = np.int64 if big else np.int32
    idx = np.empty(3 * nh + 4 * nb, dtype=itype)
    val = np.empty(3 * nh + 4 * nb)
    I, V = idx[:3 * nh].reshape(nh, 3), val[:3 * nh].reshape(nh, 3)
    I[:, 0], I[:, 1], I[:, 2] = fi, qcol, qcol + 1
    V[:, 0], V[:, 1], V[:, 2] = 0.5, 1.0, -u
    if nb:
        u_, w_ = fi[boundary], t.he_tip[boundary]
        idx[3 * nh:] = np.stack([u_, w_, u_, w_], axis=1).ravel()
        val[3 * nh:] = np.stack(boundary_weights, axis=1).ravel()
    indptr = np.empty(n_rows + 1, dtype=itype)
    indptr[:nh + 1] = 3 * np.arange(nh + 1)
    indptr[nh + 1:] = 3 * nh + 2 * np.arange(1, 2 * nb + 1)
    # ---- A: V_f and D_f of every quad, in the order of the quads, then one row per corner of
    # the other faces
    if quad_he is not None and n_other:
        other = np.flatnonzero(~quad)
        o_he = np.flatnonzero(~quad[he_face])                  # their corners, in order
        lengths = sizes[he_face[o_he]].astype(np.int64)
        o_start = np.zeros(n_other + 1, dtype=np.int64)
        np.cumsum(lengths, out=o_start[1:])
    else:
        o_start = np.zeros(1, dtype=np.int64)
    q_nnz = 8 * n_quad
    a_idx = np.empty(q_nnz + int(o_start[-1]), dtype=itype)
    a_val = np.empty(q_nnz + int(o_start[-1]))
    a_ptr = np.empty(n_aux + 1, dtype=itype)
    a_ptr[:2 * n_quad + 1] = 4 * np.arange(2 * n_quad + 1)
    qi = a_idx[:q_nnz].reshape(n_quad, 2, 4)
    qv = a_val[:q_nnz].reshape(n_quad, 2, 4)
    if quad_he is None:
        qi[:, 0] = qi[:, 1] = fi.reshape(-1, 4)
        qv[:, 0] = a.reshape(-1, 4)
    else:
        qi[:, 0] = qi[:, 1] = fi[quad_he].reshape(-1, 4)
        qv[:, 0] = a[quad_he].reshape(-1, 4)
    qv[:, 1] = [1.0, -1.0, 1.0, -1.0]
    if n_other:
        a_ptr[2 * n_quad + 1:] = q_nnz + o_start[1:]
        row_of = np.full(nh, -1, dtype=np.int64)
        row_of[o_he] = np.arange(n_other)
        oi, ov = a_idx[q_nnz:], a_val[q_nnz:]
        for n in np.unique(sizes[other]):
            n = int(n)
            faces = other[sizes[other] == n]
            he = t.face_offsets[faces][:, None] + np.arange(n)[None, :]
            W = face_weights(c[he])
            k = np.arange(n)
            diag = W[:, k, k].copy()
            W[:, k, k] = 0.0
            slot = o_start[row_of[he]][:, :, None] + k[None, None, :]
            oi[slot] = fi[he][:, None, :]
            ov[slot] = W
            h = he.ravel()
            V[h, 0], V[h, 1], V[h, 2] = diag.ravel(), 1.0, 0.0
            I[h, 1] = nv + 2 * n_quad + row_of[h]
            I[h, 2] = fi[h]
    A = sp.csr_matrix((a_val, a_idx, a_ptr), shape=(n_aux, nv))
    B = sp.csr_matrix((val, idx, indptr), shape=(n_rows, nv + n_aux))
    return Step(B, A)


def cross_intervals(t, ko, kt, average):
    """At the new point of every corner h: ``(x_plus, x_minus)``, the intervals of its edges that
    cross ``e+ = edge(h)`` and ``e- = edge(prev h)`` (eqs. 3.15 / 3.16)."""
    prv = t.he_prev
    kp = kt[prv]                                 # d_{i,i-1}: at P_i for e-
    if not average:
        return 0.5 * kp, 0.5 * ko
    twin = t.he_twin
    if (twin >= 0).all():
        # e+' = next(twin h) (the spoke clockwise of e+, away from the face), at P_i: ko there;
        # e-' = the spoke after e- (edge of prev(twin(prev h))), at P_i: kt of that prev
        xp = 0.25 * (kp + ko[t.he_next][twin])
        xm = 0.25 * (ko + kp[twin][prv])
        return xp, xm
    rcw = t.he_rot_cw
    xp = np.where(rcw >= 0, 0.25 * (kp + ko[np.maximum(rcw, 0)]), 0.5 * kp)
    rot = t.he_rot
    xm = np.where(rot >= 0, 0.25 * (ko + kt[prv[np.maximum(rot, 0)]]), 0.5 * ko)
    return xp, xm


def boundary_half_edges(t):
    """Outgoing and incoming boundary half-edge of every vertex (-1 elsewhere)."""
    bh = np.flatnonzero(t.he_twin < 0)
    out_he = np.full(t.n_vertices, -1, dtype=np.int64)
    in_he = np.full(t.n_vertices, -1, dtype=np.int64)
    out_he[t.face_indices[bh]] = bh
    in_he[t.he_tip[bh]] = bh
    return bh, out_he, in_he


def child_knots(t, K, ko, kt, average):
    """(n_e', 2) intervals of the refined edges. The child edges of :func:`refine_dual` are its
    E-face half-edges (edge ``4e + k``: position k of edge e's E-face, ``(next a, a, next b, b)``
    or ``(next a, a, B0, B1)``), then one boundary edge ``B1(p) -> B0(s)`` per boundary vertex;
    column 0 is the interval at the origin of that half-edge, column 1 at its tip."""
    ne = t.n_edges
    nxt = t.he_next
    a, b = t.edge_he[:, 0], t.edge_he[:, 1]
    inner = b >= 0
    closed = inner.all()
    bb = b if closed else np.where(inner, b, a)
    na, nb_ = nxt[a], nxt[bb]
    xp, xm = cross_intervals(t, ko, kt, average)
    bdv = np.flatnonzero(t.boundary_vertex_mask)
    # built as two contiguous rows (origin, tip) and handed over as their (n, 2) transpose
    out = np.empty((2, 4 * ne + len(bdv)))
    O, T = out[0, :4 * ne].reshape(ne, 4), out[1, :4 * ne].reshape(ne, 4)
    O[:, 0], T[:, 0] = 0.5 * K[:, 1], 0.5 * K[:, 0]          # F-edges: d/2 at each end
    O[:, 2], T[:, 2] = 0.5 * K[:, 0], 0.5 * K[:, 1]          # (and B0 -> B1 on a boundary)
    O[:, 1] = xp[a]
    T[:, 3] = xm[na]
    if closed:
        T[:, 1], O[:, 3] = xm[nb_], xp[b]
    else:
        T[:, 1] = np.where(inner, xm[nb_], O[:, 1])
        O[:, 3] = np.where(inner, xp[bb], T[:, 3])
    if len(bdv):
        _, out_he, in_he = boundary_half_edges(t)
        out[0, 4 * ne:] = 0.5 * kt[in_he[bdv]]
        out[1, 4 * ne:] = 0.5 * ko[out_he[bdv]]
    return out.T


@register
class NurssQuadratic(Subdivider):
    """Quadratic NURSS (non-uniform Doo-Sabin); ``knot_update`` is ``"halve"`` (eq. 3.15, the
    default) or ``"average"`` (eq. 3.16). See the module docstring."""

    name = "nurss-quadratic"

    def __init__(self, knot_update="halve", **options):
        super().__init__(**options)
        if knot_update not in KNOT_UPDATES:
            raise CageError(f"{self.name}: knot_update must be one of {KNOT_UPDATES}, "
                            f"got {knot_update!r}")
        self.knot_update = knot_update

    def grow(self, v, e, f, h, b):
        return h + 2 * b, (4 * e + 2 * h + 2 * b + 2 * b) // 2, f + e + v, 4 * e + 2 * h + 2 * b, 2 * b

    def step(self, cage):
        t = cage.topology
        child_topo, boundary = refine_dual(t)
        K = cage.edge_knots
        if np.isnan(K).any():
            K = cage.resolved_knots()
        ko, kt = directed_intervals(t, K)
        c = corner_products(t, ko, kt)
        step = new_point_step(t, c, boundary, curve_edge_weights(ko[boundary], kt[boundary]),
                              child_topo.n_vertices)
        knots = child_knots(t, K, ko, kt, self.knot_update == "average")
        holes = np.zeros(child_topo.n_faces, dtype=bool)
        holes[:cage.n_faces] = cage.face_holes
        child = Cage.from_topology(None, child_topo, edge_knots=knots, boundary=cage.boundary,
                                   default_knot=cage.default_knot, face_holes=holes)
        return step, child

    def limit_masks(self, cage):
        return limit_masks(cage, self.knot_update == "average")

    def __repr__(self):
        return f"<Subdivider {self.name} knot_update={self.knot_update}>"


# ---- limit masks -----------------------------------------------------------------------------
def _regular_polygon(m):
    ang = 2 * np.pi * np.arange(m) / m
    return np.stack([np.cos(ang), np.sin(ang)], axis=1)


def face_limit(cv):
    """Limit functional ``l`` and tangent functionals of faces with corner products ``cv``
    (N, m), corners counter-clockwise: where their refinement (eq. 3.13, the same at every level)
    converges to, and the tangent plane there. (N, m) arrays each."""
    N, m = cv.shape
    C = cv.sum(axis=1)
    L = np.empty((N, m))
    T1 = np.empty((N, m))
    T2 = np.empty((N, m))
    X = _regular_polygon(m)
    # Doo-Sabin's mask (sum c = 0, or all c equal): centroid, cos / sin
    uniform = (C <= 0) | (cv.max(axis=1) - cv.min(axis=1) <= 1e-14 * cv.max(axis=1))
    L[uniform], T1[uniform], T2[uniform] = 1.0 / m, X[:, 0], X[:, 1]
    tensor = np.zeros(N, dtype=bool)
    if m == 4:
        p, q = cv[:, 0] * cv[:, 2], cv[:, 1] * cv[:, 3]
        tensor = ~uniform & (np.abs(p - q) <= 1e-12 * np.maximum(p, q))
        c = cv[tensor] / C[tensor, None]
        row0, row1 = c[:, 0] + c[:, 1], c[:, 2] + c[:, 3]
        col0, col1 = c[:, 0] + c[:, 3], c[:, 1] + c[:, 2]
        L[tensor] = c
        T1[tensor] = np.stack([-row0, row0, row1, -row1], axis=1)
        T2[tensor] = np.stack([-col0, -col1, col1, col0], axis=1)
    rest = np.flatnonzero(~uniform & ~tensor)
    if len(rest):
        W = face_weights(cv[rest])
        P = W.copy()
        for _ in range(14):
            P = P @ P
        L[rest] = P.mean(axis=1)
        w, vl = np.linalg.eig(np.transpose(W, (0, 2, 1)))
        order = np.argsort(-np.abs(w), axis=1)
        ar = np.arange(len(rest))
        i2, i3 = order[:, 1], order[:, 2]
        v2, v3 = vl[ar, :, i2], vl[ar, :, i3]
        cplx = np.abs(w[ar, i2].imag) > 1e-12
        a = np.real(v2)
        b = np.where(cplx[:, None], np.imag(v2), np.real(v3))
        pa, pb = a @ X, b @ X
        z = pa[:, 0] * pb[:, 1] - pa[:, 1] * pb[:, 0]
        b = np.where((z < 0)[:, None], -b, b)
        bad = ~(np.abs(z) > 1e-9 * (np.linalg.norm(pa, axis=1) * np.linalg.norm(pb, axis=1)
                                    + 1e-300))
        a[bad], b[bad] = X[:, 0], X[:, 1]
        T1[rest], T2[rest] = a, b
    return L, T1, T2


def limit_masks(cage, average=False):
    """``(L, T1, T2)`` at the vertices of ``cage`` (see the module docstring)."""
    t = cage.topology
    nv, nh = t.n_vertices, t.n_halfedges
    ko, kt = directed_intervals(t, cage.resolved_knots())
    Wm = new_point_matrix(t, corner_products(t, ko, kt))         # new point of every corner
    xp, xm = cross_intervals(t, ko, kt, average)
    r_off, r_he = t.vertex_rings()
    count = np.diff(r_off)
    bd = t.boundary_vertex_mask
    corner_part = [[[], [], []] for _ in range(3)]               # (n_v x n_h) on new corners
    point_part = [[[], [], []] for _ in range(3)]                # (n_v x n_v) on the points
    for m in np.unique(count[~bd]):
        m = int(m)
        vs = np.flatnonzero(~bd & (count == m))
        R = r_he[r_off[vs][:, None] + np.arange(m)]
        # V-face corner k (the new point of R_k): intervals from its neighbours R_{k-1}, R_{k+1}
        cv = xm[np.roll(R, 1, axis=1)] * xp[np.roll(R, -1, axis=1)]
        for part, vec in zip(corner_part, face_limit(cv)):
            part[0].append(np.repeat(vs, m))
            part[1].append(R.ravel())
            part[2].append(vec.ravel())
    bv = np.flatnonzero(bd)
    if len(bv):
        _, out_he, in_he = boundary_half_edges(t)
        s, p = out_he[bv], in_he[bv]
        a, b = t.face_indices[p], t.he_tip[s]
        _, _, p_u, p_w = curve_edge_weights(ko[p], kt[p])        # B1(p) on (a, v)
        s_u, s_w, _, _ = curve_edge_weights(ko[s], kt[s])        # B0(s) on (v, b)
        x, y = 0.5 * kt[p], 0.5 * ko[s]                          # their intervals
        wl, wr = _div(y, x + y, 0.5), _div(x, x + y, 0.5)
        Lw = np.stack([wl * p_u, wl * p_w + wr * s_u, wr * s_w], axis=1)
        Tw = np.stack([-p_u, s_u - p_w, s_w], axis=1)
        cols = np.stack([a, bv, b], axis=1)
        rows = np.repeat(bv, 3)
        for part, w in zip(point_part, (Lw, Tw, -Lw)):
            part[0].append(rows)
            part[1].append(cols.ravel())
            part[2].append(w.ravel())
        # across: towards the mean of the vertex's new corners
        owner = np.repeat(np.arange(len(bv)), count[bv])
        k = np.arange(len(owner)) - np.repeat(np.cumsum(count[bv]) - count[bv], count[bv])
        R = r_he[r_off[bv][owner] + k]
        corner_part[2][0].append(bv[owner])
        corner_part[2][1].append(R)
        corner_part[2][2].append(1.0 / count[bv][owner])
    out = []
    for cp, pp in zip(corner_part, point_part):
        M = coo(*cp, (nv, nh)) @ Wm
        if pp[0]:
            M = M + coo(*pp, (nv, nv))
        out.append(M.tocsr())
    return tuple(out)
