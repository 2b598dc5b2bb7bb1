"""Sharpness bookkeeping shared by the primal schemes (Catmull-Clark, Loop): SPEC §2, §6.

Vertex rules follow OpenSubdiv's ``Sdc::Crease``: a vertex is SMOOTH (0 or 1 sharp incident
edges, a dart), CREASE (2) or CORNER (3 or more, or vertex sharpness > 0); an edge counts as sharp
while its sharpness is > 0. Where the rule of the parent and the child differ (a semi-sharp
feature decays), the two rules are blended by the parent's fractional sharpness.
"""

import numpy as np

from ..cage import INFINITE_SHARPNESS

SMOOTH, CREASE, CORNER = 0, 1, 2


def effective_edge_sharpness(cage):
    """Edge sharpness with boundary edges infinitely sharp and >= 10 as ``inf``."""
    s = np.array(cage.edge_sharpness, dtype=float)
    s[s >= INFINITE_SHARPNESS] = np.inf
    s[cage.topology.boundary_edge_mask] = np.inf
    return s


def effective_vertex_sharpness(cage):
    """Vertex sharpness, with the corners that ``edge-and-corner`` adds (one incident face)."""
    v = np.array(cage.vertex_sharpness, dtype=float)
    v[v >= INFINITE_SHARPNESS] = np.inf
    if cage.boundary == "edge-and-corner":
        t = cage.topology
        v[t.boundary_vertex_mask & (t.vertex_face_count == 1)] = np.inf
    return v


def decay(s):
    """Sharpness one level down (``uniform`` crease method): ``max(s - 1, 0)``, ``inf`` stays."""
    return np.maximum(s - 1.0, 0.0)


def child_edge_sharpness(cage, s):
    """(n_e, 2) sharpness of the two children of each edge (at ``edge_vertices[e, 0]``, ``[e, 1]``).

    ``uniform``: both ``s - 1``. ``chaikin``: at each end ``max(0, 3/4 s + 1/4 s_adj - 1)``, with
    ``s_adj`` the mean sharpness of the other semi-sharp (finite, > 0) edges at that end (``s``
    where there are none).
    """
    if cage.crease_method != "chaikin":
        d = decay(s)
        return np.stack([d, d], axis=1)
    ev = cage.topology.edge_vertices
    nv = cage.n_vertices
    semi = np.isfinite(s) & (s > 0)
    ssum = np.bincount(ev.ravel(), weights=np.repeat(np.where(semi, s, 0.0), 2), minlength=nv)
    scnt = np.bincount(ev.ravel(), weights=np.repeat(semi.astype(float), 2), minlength=nv)
    out = np.empty((len(s), 2))
    for end in (0, 1):
        v = ev[:, end]
        other_sum = ssum[v] - np.where(semi, s, 0.0)
        other_cnt = scnt[v] - semi
        adj = np.where(other_cnt > 0, other_sum / np.maximum(other_cnt, 1), s)
        out[:, end] = np.where(np.isfinite(s), np.maximum(0.0, 0.75 * s + 0.25 * adj - 1.0), s)
    out[s == 0] = 0.0
    return out


def vertex_rules(cage, s_edge, s_vertex, s_edge_child, s_vertex_child):
    """Per vertex: parent rule, child rule and the weight of the parent rule (1 unless blended).

    ``s_edge_child`` is (n_e, 2) as from :func:`child_edge_sharpness`: the child edge at each end.
    """
    t = cage.topology
    ev = t.edge_vertices
    nv = cage.n_vertices
    sharp_p = s_edge > 0
    n_p = np.bincount(ev.ravel(), weights=np.repeat(sharp_p, 2).astype(float), minlength=nv)
    sharp_c = s_edge_child > 0
    n_c = np.bincount(ev.ravel(), weights=sharp_c.ravel().astype(float), minlength=nv)
    rule_p = np.where((n_p >= 3) | (s_vertex > 0), CORNER, np.where(n_p == 2, CREASE, SMOOTH))
    rule_c = np.where((n_c >= 3) | (s_vertex_child > 0), CORNER, np.where(n_c == 2, CREASE, SMOOTH))
    # OpenSubdiv's fractional weight: mean parent sharpness over the features that vanish
    vanish = sharp_p[:, None] & ~sharp_c
    t_sum = np.bincount(ev.ravel(), weights=np.where(vanish, np.repeat(s_edge, 2).reshape(-1, 2),
                                                     0.0).ravel(), minlength=nv)
    t_cnt = np.bincount(ev.ravel(), weights=vanish.ravel().astype(float), minlength=nv)
    vv = (s_vertex > 0) & (s_vertex_child <= 0)
    t_sum = t_sum + np.where(vv, s_vertex, 0.0)
    t_cnt = t_cnt + vv
    weight = np.where(t_cnt > 0, np.minimum(t_sum / np.maximum(t_cnt, 1), 1.0), 1.0)
    weight = np.where(rule_p == rule_c, 1.0, weight)
    return rule_p, rule_c, weight


def classify(cage, s_edge, s_vertex):
    """The rule of each vertex at this level (no blending): used by limit masks."""
    ev = cage.topology.edge_vertices
    n = np.bincount(ev.ravel(), weights=np.repeat(s_edge > 0, 2).astype(float),
                    minlength=cage.n_vertices)
    return np.where((n >= 3) | (s_vertex > 0), CORNER, np.where(n == 2, CREASE, SMOOTH))


def crease_entries(ev, sharp, coef, row_offset=0):
    """Triplets ``(v, other end, coef[v] / 8)`` of the crease rule over the ``sharp`` edges."""
    rows, cols, vals = [], [], []
    for end in (0, 1):
        v = ev[:, end]
        m = sharp[:, end] if sharp.ndim == 2 else sharp
        m = m & (coef[v] != 0)
        rows.append(v[m] + row_offset)
        cols.append(ev[m, 1 - end])
        vals.append(coef[v[m]] / 8.0)
    return rows, cols, vals
