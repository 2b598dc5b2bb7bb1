"""Catmull-Clark (thesis 3.2.2, eqs. 3.9-3.12; SPEC §2) with creases, darts, corners, semi-sharp.

Refined points are ``[vertex points (n_v); edge points (n_e); face points (n_f)]`` over the
columns ``[P; F]`` (``F`` the face points, see :mod:`..stencils`); the topology is
:func:`..topology.refine_primal`.
"""

import numpy as np

from ..cage import Cage
from ..stencils import Step, coo, rows_matrix
from ..topology import refine_primal
from . import register
from ._sharp import (CORNER, CREASE, SMOOTH, child_edge_sharpness, classify, crease_entries,
                     effective_edge_sharpness, effective_vertex_sharpness, vertex_rules)
from ._rings import RingRows, csr_from_blocks
from .base import Subdivider


def face_point_matrix(t):
    """F = centroid of each face (eq. 3.9): (n_f x n_v)."""
    return rows_matrix(t.face_offsets, t.face_indices, 1.0 / t.face_sizes[t.he_face], t.n_vertices)


def edge_rows(t, s):
    """Edge points (eq. 3.10), 4 slots a row ``[P_i, P_j, F_L, F_R]``: smooth
    ``(P_i + P_j + F_L + F_R)/4``, sharp the midpoint, semi-sharp ``s * midpoint + (1 - s) *
    smooth``. Columns ``[P; F]``."""
    nv, ne = t.n_vertices, t.n_edges
    ev, ef = t.edge_vertices, t.edge_faces
    w = np.clip(s, 0.0, 1.0)
    inner = ef[:, 1] >= 0
    w = np.where(inner, w, 1.0)
    idx = np.stack([ev[:, 0], ev[:, 1], nv + ef[:, 0], nv + np.where(inner, ef[:, 1], ef[:, 0])], 1)
    vw = 0.5 * w + 0.25 * (1.0 - w)
    fw = 0.25 * (1.0 - w)
    val = np.stack([vw, vw, fw, fw], 1)
    return 4 * np.arange(ne + 1), idx.ravel(), val.ravel()


def vertex_rows(t, rule_p, rule_c, w, s_edge, s_child):
    """Vertex points (eqs. 3.11-3.12 and the sharp rules), one row per vertex laid out by
    :class:`RingRows`; the parent and child rules blended by ``w`` (SPEC §6).

    smooth ``(n-2)/n V + 1/n^2 sum(neighbours) + 1/n^2 sum(F)``; crease ``3/4 V + 1/8 (P_a + P_b)``
    over the sharp spokes (those of the parent for the parent's rule, of the child for the
    child's); corner ``V``."""
    rr = RingRows(t)
    coef = {r: np.where(rule_p == r, w, 0.0) + np.where(rule_c == r, 1.0 - w, 0.0)
            for r in (SMOOTH, CREASE, CORNER)}
    n = rr.n.astype(float)
    inv2 = coef[SMOOTH] / np.maximum(n, 1.0) ** 2
    self_w = coef[SMOOTH] * (n - 2.0) / np.maximum(n, 1.0) + 0.75 * coef[CREASE] + coef[CORNER]
    o = rr.spoke_owner
    e = rr.spoke_edge
    end = rr.spoke_end(t.edge_vertices)
    sharp_p = (s_edge[e] > 0) & (rule_p[o] == CREASE)
    sharp_c = (s_child[e, end] > 0) & (rule_c[o] == CREASE)
    spoke_w = inv2[o] + 0.125 * (np.where(sharp_p, w[o], 0.0) + np.where(sharp_c, 1.0 - w[o], 0.0))
    face_w = inv2[rr.corner_owner]
    idx, val = rr.fill(self_w, spoke_w, face_w, t.n_vertices)
    return rr.start, idx, val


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
        nv, ne, nf = t.n_vertices, t.n_edges, t.n_faces
        s_edge = effective_edge_sharpness(cage)
        s_vertex = effective_vertex_sharpness(cage)
        s_child = child_edge_sharpness(cage, s_edge)
        v_child = np.maximum(s_vertex - 1.0, 0.0)
        rule_p, rule_c, w = vertex_rules(cage, s_edge, s_vertex, s_child, v_child)
        B = csr_from_blocks([vertex_rows(t, rule_p, rule_c, w, s_edge, s_child),
                             edge_rows(t, s_edge),
                             (np.arange(nf + 1), nv + np.arange(nf), np.ones(nf))],
                            (nv + ne + nf, nv + nf))
        child_topo = refine_primal(t)
        edge_s = np.zeros(child_topo.n_edges)
        base = np.array(cage.edge_sharpness, dtype=float)
        base[~np.isfinite(s_edge) & ~t.boundary_edge_mask] = np.inf
        cs = child_edge_sharpness(cage, base)
        edge_s[0:2 * ne:2] = cs[:, 0]
        edge_s[1:2 * ne:2] = cs[:, 1]
        vert_s = np.zeros(child_topo.n_vertices)
        vert_s[:nv] = np.maximum(np.asarray(cage.vertex_sharpness, dtype=float) - 1.0, 0.0)
        child = Cage.from_topology(
            None, child_topo, edge_sharpness=edge_s, vertex_sharpness=vert_s,
            boundary=cage.boundary, crease_method=cage.crease_method,
            default_knot=cage.default_knot, face_holes=cage.face_holes[t.he_face])
        return Step(B, face_point_matrix(t)), child

    def limit_masks(self, cage):
        t = cage.topology
        if not t.is_quad:
            # the limit of a vertex is that of its child: go through one step
            step, child = self.step(cage)
            m = step.matrix()[:cage.n_vertices]
            return tuple((x[:cage.n_vertices] @ m).tocsr() for x in self.limit_masks(
                child.with_points(np.zeros((child.n_vertices, 3)))))
        return limit_masks_quads(cage, classify(cage, effective_edge_sharpness(cage),
                                                effective_vertex_sharpness(cage)),
                                 effective_edge_sharpness(cage))


def limit_masks_quads(cage, rule, s_edge):
    """Limit positions and tangents on an all-quad mesh (SPEC §2).

    Interior: ``(n^2 V + 4 sum e_k + sum f_k) / (n (n + 5))`` and the tangents
    ``sum A_n cos(2 pi k/n) e_k + (cos(2 pi k/n) + cos(2 pi (k+1)/n)) f_k`` (and shifted by one).
    Crease / boundary: ``2/3 V + 1/6 (P_a + P_b)``, along ``P_a - P_b``, across from the
    boundary B-spline (exact at regular vertices, a sine-weighted generalisation elsewhere).
    Corner: ``V``.
    """
    t = cage.topology
    nv = t.n_vertices
    h = np.arange(t.n_halfedges)
    v = t.face_indices
    e_nb = t.he_tip
    f_nb = t.face_indices[t.he_next[t.he_next]]
    n = t.valence.astype(float)
    k = t.he_ring_position.astype(float)
    bd = t.boundary_vertex_mask
    sharp = s_edge > 0
    n_sharp = np.bincount(t.edge_vertices.ravel(), weights=np.repeat(sharp, 2).astype(float),
                          minlength=nv)
    dart = (rule == SMOOTH) & (n_sharp == 1)
    smooth = (rule == SMOOTH) & ~dart
    # ---- positions
    rows, cols, vals = _dart_positions(t, dart, sharp, k, e_nb, f_nb)
    sv = smooth[v]
    wn = 1.0 / (n * (n + 5.0))
    rows += [np.flatnonzero(smooth), v[sv], v[sv]]
    cols += [np.flatnonzero(smooth), e_nb[sv], f_nb[sv]]
    vals += [n[smooth] ** 2 * wn[smooth], 4.0 * wn[v[sv]], wn[v[sv]]]
    crease = rule == CREASE
    ev = t.edge_vertices
    r, c, w = crease_entries(ev, np.stack([sharp, sharp], 1), np.where(crease, 8.0 / 6.0, 0.0))
    rows += [np.flatnonzero(crease)] + r
    cols += [np.flatnonzero(crease)] + c
    vals += [np.full(int(crease.sum()), 2.0 / 3.0)] + w
    corner = rule == CORNER
    rows.append(np.flatnonzero(corner))
    cols.append(np.flatnonzero(corner))
    vals.append(np.ones(int(corner.sum())))
    L = coo(rows, cols, vals, (nv, nv))
    # ---- tangents, smooth vertices
    T = [[[], [], []], [[], [], []]]
    nn = n[v]
    A = 1.0 + np.cos(2 * np.pi / nn) + np.cos(np.pi / nn) * np.sqrt(2.0 * (9.0 + np.cos(2 * np.pi / nn)))
    for i, shift in enumerate((0.0, 1.0)):
        a0 = 2 * np.pi * (k - shift) / nn
        a1 = 2 * np.pi * (k + 1 - shift) / nn
        T[i][0] += [v[sv], v[sv]]
        T[i][1] += [e_nb[sv], f_nb[sv]]
        T[i][2] += [(A * np.cos(a0))[sv], (np.cos(a0) + np.cos(a1))[sv]]
    # ---- crease / boundary / corner: per side of the sharp spokes
    _sharp_tangents(t, rule, sharp, T)
    T1 = coo(*T[0], (nv, nv))
    T2 = coo(*T[1], (nv, nv))
    del h, bd
    return L, T1, T2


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


def _dart_positions(t, dart, sharp, k, e_nb, f_nb):
    """Triplets of the exact limit positions at darts (one sharp edge; grouped by valence)."""
    rows, cols, vals = [], [], []
    if not dart.any():
        return rows, cols, vals
    v_of = t.face_indices
    n_of = t.valence[v_of]
    # ring position of each dart's sharp spoke
    he_sharp = sharp[t.he_edge] & dart[v_of]
    sharp_pos = np.zeros(t.n_vertices, dtype=np.int64)
    sharp_pos[v_of[he_sharp]] = k[he_sharp].astype(np.int64)
    # a dart's sharp edge may be only the incoming one of a corner: not on quads in the interior
    on = dart[v_of]
    rel = (k.astype(np.int64) - sharp_pos[v_of]) % np.maximum(n_of, 1)
    for n in np.unique(n_of[on]):
        w = dart_limit_weights(int(n))
        sel = on & (n_of == n)
        verts = np.flatnonzero(dart & (t.valence == n))
        rows += [verts, v_of[sel], v_of[sel]]
        cols += [verts, e_nb[sel], f_nb[sel]]
        vals += [np.full(len(verts), w[0]), w[1 + rel[sel]], w[1 + n + rel[sel]]]
    return rows, cols, vals


def _sharp_tangents(t, rule, sharp, T):
    """Tangent triplets of crease and corner vertices (added to ``T``)."""
    nv = t.n_vertices
    r_off, r_he = t.vertex_rings()
    count = np.diff(r_off)
    bd = t.boundary_vertex_mask
    n_sp = count + bd                                   # spokes: corners (+1 on a boundary)
    # spoke arrays over all vertices: neighbour vertex, sharp flag, and the face diagonal after it
    sp_v = np.repeat(np.arange(nv), n_sp)
    sp_off = np.zeros(nv + 1, dtype=np.int64)
    np.cumsum(n_sp, out=sp_off[1:])
    pos = np.arange(len(sp_v)) - sp_off[sp_v]
    he_of = np.full(len(sp_v), -1)
    idx_corner = sp_off[np.repeat(np.arange(nv), count)] + (np.arange(len(r_he)) - r_off[
        np.repeat(np.arange(nv), count)])
    he_of[idx_corner] = r_he
    nb = np.empty(len(sp_v), dtype=np.int64)
    nb[idx_corner] = t.he_tip[r_he]
    diag = np.full(len(sp_v), -1, dtype=np.int64)
    diag[idx_corner] = t.face_indices[t.he_next[t.he_next[r_he]]]
    is_sharp = np.zeros(len(sp_v), dtype=bool)
    is_sharp[idx_corner] = sharp[t.he_edge[r_he]]
    bdv = np.flatnonzero(bd)
    last = sp_off[bdv + 1] - 1                          # the incoming boundary edge
    last_he = t.he_prev[r_he[r_off[bdv + 1] - 1]]
    nb[last] = t.face_indices[last_he]
    is_sharp[last] = True
    crease = rule[sp_v] == CREASE
    corner = rule[sp_v] == CORNER
    # index of the first sharp spoke of each vertex, and of the second
    first = np.full(nv, -1)
    sh_idx = np.flatnonzero(is_sharp)
    first[sp_v[sh_idx[::-1]]] = pos[sh_idx[::-1]]
    later = is_sharp & (pos > first[sp_v])
    second = np.full(nv, -1)
    li = np.flatnonzero(later)
    second[sp_v[li[::-1]]] = pos[li[::-1]]
    vtx = sp_v
    m = np.where(bd[vtx], n_sp[vtx] - 1, n_sp[vtx])     # ring length (angle period)
    ia, ib = first[vtx], second[vtx]
    rel = np.mod(pos - ia, np.maximum(m, 1))
    j = np.mod(ib - ia, np.maximum(m, 1))
    j = np.where(bd[vtx], n_sp[vtx] - 1, j)
    # side 1: rel in [0, j]; side 2: rel in [j, m] (interior creases only)
    for side in (1, 2):
        if side == 1:
            q = rel.astype(float)
            span = j.astype(float)
            on = crease & (rel <= j)
        else:
            q = (rel - j).astype(float)
            span = (m - j).astype(float)
            on = crease & ~bd[vtx] & ((rel >= j) | (rel == 0))
            q = np.where(rel == 0, span, q)
        theta = np.pi / np.maximum(span, 1.0)
        inner_spoke = on & (q > 0) & (q < span)
        w_e = np.where(inner_spoke, 4.0 * np.sin(q * theta), 0.0)
        face_on = on & (q < span) & (diag >= 0)
        w_f = np.where(face_on, np.sin(q * theta) + np.sin((q + 1) * theta), 0.0)
        W = np.bincount(vtx, weights=w_e + w_f, minlength=nv)
        sign = 1.0 if side == 1 else -1.0
        # T2 += sign * (sum w - W (Pa + 4V + Pb) / 6)
        sel = np.flatnonzero(inner_spoke)
        T[1][0] += [vtx[sel]]
        T[1][1] += [nb[sel]]
        T[1][2] += [sign * w_e[sel]]
        sel = np.flatnonzero(face_on)
        T[1][0] += [vtx[sel]]
        T[1][1] += [diag[sel]]
        T[1][2] += [sign * w_f[sel]]
        ends = np.flatnonzero(crease & is_sharp & ((pos == ia) | (pos == ib)))
        if side == 2:
            ends = ends[~bd[vtx[ends]]]
        T[1][0] += [vtx[ends]]
        T[1][1] += [nb[ends]]
        T[1][2] += [-sign * W[vtx[ends]] / 6.0]
        cv = np.flatnonzero((rule == CREASE) & (bd | (side == 1)))
        if side == 2:
            cv = np.flatnonzero((rule == CREASE) & ~bd)
        T[1][0] += [cv]
        T[1][1] += [cv]
        T[1][2] += [-sign * W[cv] * 4.0 / 6.0]
    # T1 (along) = P_a - P_b
    a_idx = np.flatnonzero(crease & is_sharp & (pos == ia))
    b_idx = np.flatnonzero(crease & is_sharp & (pos == ib))
    T[0][0] += [vtx[a_idx], vtx[b_idx]]
    T[0][1] += [nb[a_idx], nb[b_idx]]
    T[0][2] += [np.ones(len(a_idx)), -np.ones(len(b_idx))]
    # corners: interior by a cos/sin fit of the spokes; boundary (e_0 - e_k) x (mean inside - mid)
    ci = corner & ~bd[vtx]
    ang = 2 * np.pi * pos / np.maximum(m, 1)
    T[0][0] += [vtx[ci]]
    T[0][1] += [nb[ci]]
    T[0][2] += [np.cos(ang[ci])]
    T[1][0] += [vtx[ci]]
    T[1][1] += [nb[ci]]
    T[1][2] += [np.sin(ang[ci])]
    cb = corner & bd[vtx]
    e0 = cb & (pos == 0)
    ek = cb & (pos == n_sp[vtx] - 1)
    T[0][0] += [vtx[e0], vtx[ek]]
    T[0][1] += [nb[e0], nb[ek]]
    T[0][2] += [np.ones(int(e0.sum())), -np.ones(int(ek.sum()))]
    inside = cb & ~e0 & ~ek
    fin = cb & (diag >= 0)
    cnt = np.bincount(vtx[inside], minlength=nv) + np.bincount(vtx[fin], minlength=nv)
    cnt = np.maximum(cnt, 1).astype(float)
    T[1][0] += [vtx[inside], vtx[fin], vtx[e0], vtx[ek]]
    T[1][1] += [nb[inside], diag[fin], nb[e0], nb[ek]]
    T[1][2] += [1.0 / cnt[vtx[inside]], 1.0 / cnt[vtx[fin]], -0.5 * np.ones(int(e0.sum())),
                -0.5 * np.ones(int(ek.sum()))]
    del he_of
