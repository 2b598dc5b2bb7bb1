"""Catmull-Clark (thesis 3.2.2, eqs. 3.9-3.12; SPEC §2) with creases, darts, corners, semi-sharp.

Refined points are ``[vertex points (n_v); edge points (n_e); face points (n_f)]`` over the
columns ``[P; F]`` (``F`` the face points, see :mod:`..stencils`); the topology is
:func:`..topology.refine_primal`.
"""

import numpy as np
import scipy.sparse as sp

from .._jit import njit
from ..cage import Cage
from ..stencils import Step, rows_matrix
from ..topology import refine_primal
from . import register
from ._sharp import (CORNER, CREASE, SMOOTH, LevelSharpness, classify, effective_edge_sharpness,
                     effective_vertex_sharpness)
from ._rings import RingRows
from .base import Subdivider


def _or_none(values):
    """None for an all-default (zero / False) attribute array: the child makes it when asked."""
    return values if values.any() else None


def face_point_matrix(t):
    """F = centroid of each face (eq. 3.9): (n_f x n_v)."""
    return rows_matrix(t.face_offsets, t.face_indices, 1.0 / t.face_sizes[t.he_face], t.n_vertices)


def level_matrix(t, sh):
    """The level's ``B`` on the columns ``[P; F]`` (SPEC §2, §6), rows
    ``[vertex points; edge points; face points]``, filled by :func:`_level_rows`.

    Vertex rows (eqs. 3.11-3.12 and the sharp rules) are laid out ``[V, spokes, faces]`` as
    :class:`RingRows`; the parent and child rules blended by the weight ``w`` (SPEC §6): smooth
    ``(n-2)/n V + 1/n^2 sum(neighbours) + 1/n^2 sum(F)``; crease ``3/4 V + 1/8 (P_a + P_b)`` over
    the sharp spokes (those of the parent for the parent's rule, of the child for the child's);
    corner ``V``. Edge rows (eq. 3.10) ``[P_i, P_j, F_L, F_R]``: smooth
    ``(P_i + P_j + F_L + F_R)/4``, sharp the midpoint, semi-sharp ``w * midpoint + (1 - w) *
    smooth`` with ``w`` the midpoint's weight (``LevelSharpness.edge_weight``). Face rows: ``F``.
    """
    nv, ne, nf = t.n_vertices, t.n_edges, t.n_faces
    r_off, r_he = t.vertex_rings()
    bd = t.boundary_vertex_mask
    rule_p, rule_c, w = sh.rule_parent, sh.rule_child, sh.weight
    coef = {r: np.where(rule_p == r, w, 0.0) + np.where(rule_c == r, 1.0 - w, 0.0)
            for r in (SMOOTH, CREASE, CORNER)}
    n = (np.diff(r_off) + bd).astype(float)
    inv2 = coef[SMOOTH] / np.maximum(n, 1.0) ** 2
    self_w = coef[SMOOTH] * (n - 2.0) / np.maximum(n, 1.0) + 0.75 * coef[CREASE] + coef[CORNER]
    crease_p = np.where(rule_p == CREASE, 0.125 * w, 0.0)
    crease_c = np.where(rule_c == CREASE, 0.125 * (1.0 - w), 0.0)
    any_crease = bool((crease_p > 0).any() or (crease_c > 0).any())
    nnz = int(r_off[-1]) * 2 + nv + int(bd.sum()) + 4 * ne + nf
    I = np.int32 if nnz < 2 ** 31 - 1 else np.int64
    indptr = np.empty(nv + ne + nf + 1, dtype=I)
    indices = np.empty(nnz, dtype=I)
    data = np.empty(nnz)
    ew = np.asarray(sh.edge_weight, dtype=float)
    _level_rows(r_off, r_he, t.he_tip, t.he_prev, t.face_indices, t.he_face, bd, self_w, inv2,
                any_crease, crease_p, crease_c, t.he_edge if any_crease else r_he,
                t.edge_vertices, sh.edge > 0, sh.edge_child > 0, t.edge_faces, ew, nv, ne, nf,
                indptr, indices, data)
    B = sp.csr_matrix((data, indices, indptr), shape=(nv + ne + nf, nv + nf))
    if (data == 0).any():
        B.eliminate_zeros()
    return B


@njit
def _level_rows(r_off, r_he, he_tip, he_prev, face_indices, he_face, bd, self_w, inv2,
                any_crease, crease_p, crease_c, he_edge, ev, sharp, sharp_child, ef, ew,
                nv, ne, nf, indptr, indices, data):
    """Fill the CSR arrays of :func:`level_matrix` (its docstring has the rules)."""
    k = 0
    for v in range(nv):
        indptr[v] = k
        a, b = r_off[v], r_off[v + 1]
        m = b - a
        isb = bd[v]
        indices[k] = v
        data[k] = self_w[v]
        s = k + 1                    # spokes
        f = s + m + isb              # faces
        for i in range(m):
            h = r_he[a + i]
            indices[s + i] = he_tip[h]
            data[s + i] = inv2[v]
            indices[f + i] = nv + he_face[h]
            data[f + i] = inv2[v]
        if isb:
            incoming = he_prev[r_he[b - 1]]
            indices[s + m] = face_indices[incoming]
            data[s + m] = inv2[v]
        if any_crease and (crease_p[v] > 0 or crease_c[v] > 0):
            for i in range(m + isb):
                h = r_he[a + i] if i < m else he_prev[r_he[b - 1]]
                e = he_edge[h]
                end = 1 if ev[e, 0] != v else 0
                if sharp[e]:
                    data[s + i] += crease_p[v]
                if sharp_child[e, end]:
                    data[s + i] += crease_c[v]
        k = f + m
    for e in range(ne):
        indptr[nv + e] = k
        inner = ef[e, 1] >= 0
        w = ew[e] if inner else 1.0
        vw = 0.5 * w + 0.25 * (1.0 - w)
        fw = 0.25 * (1.0 - w)
        indices[k] = ev[e, 0]
        indices[k + 1] = ev[e, 1]
        indices[k + 2] = nv + ef[e, 0]
        indices[k + 3] = nv + (ef[e, 1] if inner else ef[e, 0])
        data[k] = vw
        data[k + 1] = vw
        data[k + 2] = fw
        data[k + 3] = fw
        k += 4
    for i in range(nf):
        indptr[nv + ne + i] = k
        indices[k] = nv + i
        data[k] = 1.0
        k += 1
    indptr[nv + ne + nf] = k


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
        sh = LevelSharpness(cage)             # OpenSubdiv rules, weights, decay, holes (SPEC §6)
        B = level_matrix(t, sh)
        child_topo = refine_primal(t)
        edge_s = np.zeros(child_topo.n_edges)
        cs = sh.child_edge_values()
        edge_s[0:2 * ne:2] = cs[:, 0]
        edge_s[1:2 * ne:2] = cs[:, 1]
        vert_s = np.zeros(child_topo.n_vertices)
        vert_s[:nv] = sh.child_vertex_values()
        child = Cage.from_topology(
            None, child_topo, edge_sharpness=_or_none(edge_s), vertex_sharpness=_or_none(vert_s),
            boundary=cage.boundary, crease_method=cage.crease_method,
            default_knot=cage.default_knot, face_holes=_or_none(sh.holes[t.he_face]))
        return Step(B, face_point_matrix(t)), child

    def limit_masks(self, cage):
        t = cage.topology
        if not t.is_quad:
            # the limit of a vertex is that of its child: go through one step
            step, child = self.step(cage)
            m = step.matrix()
            return tuple((x[:cage.n_vertices] @ m).tocsr() for x in self.limit_masks(child))
        return limit_masks_quads(cage, classify(cage, effective_edge_sharpness(cage),
                                                effective_vertex_sharpness(cage)),
                                 effective_edge_sharpness(cage))


def limit_masks_quads(cage, rule, s_edge):
    """Limit positions and tangents on an all-quad mesh (SPEC §2).

    Smooth: ``(n^2 V + 4 sum e_k + sum f_k) / (n (n + 5))`` and the tangents
    ``sum A_n cos(2 pi k/n) e_k + (cos(2 pi k/n) + cos(2 pi (k+1)/n)) f_k`` (and shifted by one
    spoke). These weights depend only on the valence and the slot, so each mask's values are one
    gather from a small table (:func:`smooth_limit_tables`). The few feature vertices (darts,
    creases, boundaries, corners) then get their weights from :func:`feature_masks`. All three
    masks share one row layout (:class:`RingRows`, the face slots holding the vertex opposite in
    each quad), so they are three CSR matrices on one index array.
    """
    t = cage.topology
    nv = t.n_vertices
    rr = RingRows(t)
    sharp = s_edge > 0
    if (sharp & ~t.boundary_edge_mask).any():
        n_sharp = np.bincount(t.edge_vertices.ravel(), weights=np.repeat(sharp, 2).astype(float),
                              minlength=nv)
    else:
        n_sharp = 2.0 * t.boundary_vertex_mask
    dart = (rule == SMOOTH) & (n_sharp == 1)
    diag = t.face_indices[t.he_next[t.he_next[rr.corner]]]
    idx = rr.columns(face_cols=diag)
    nmax = int(rr.n.max()) if nv else 1
    code = rr.slot_codes(nmax)
    features = feature_masks(t, rr, rule, sharp, dart, diag)
    out = []
    for which, table in enumerate(smooth_limit_tables(nmax)):
        val = table.take(code)
        if features is not None:
            special, sel, csel, parts = features
            if which:                       # darts keep the smooth tangents
                keep = ~dart
                special = special & keep
                sel = sel[keep[rr.spoke_owner[sel]]]
                csel = csel[keep[rr.corner_owner[csel]]]
                part = [parts[which][0], parts[which][1][keep[rr.spoke_owner[features[1]]]],
                        parts[which][2][keep[rr.corner_owner[features[2]]]]]
            else:
                part = parts[which]
            v = np.flatnonzero(special)
            val[rr.start[v]] = part[0][v]
            val[rr.spoke_slot[sel]] = part[1]
            val[rr.face_slot[csel]] = part[2]
        out.append(rr.matrix(idx, val, nv))
    return tuple(out)


def smooth_limit_tables(nmax):
    """Weights of the smooth limit masks L, T1, T2 by ``(valence n, slot)`` (see
    :meth:`RingRows.slot_codes`): flattened tables to gather from."""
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
