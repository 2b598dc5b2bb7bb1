"""Cubic NURSS (SPEC §5): Catmull-Clark with equal intervals, bicubic knot insertion on grids,
the 1-D rules with double and triple knots, zero-interval features, limit masks."""

import os
import sys

import numpy as np
import pytest
from scipy.interpolate import BSpline

from SubdivWorkbench.core import Cage, CageError, make_subdivider

from .refs import boundary_loop
from .shapes import CUBE_FACES, CUBE_POINTS, mixed_cage, open_grid, torus

NC = make_subdivider("nurss-cubic")     # first: the registry loads every scheme only when empty
CC = make_subdivider("catmull-clark")

from SubdivWorkbench.core.schemes import nurss_cubic as ncmod  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


# ---- cages -----------------------------------------------------------------------------------
def open_prism():
    """The mixed cage without its top pentagon: n-gons, valences 3..5 and a boundary."""
    pts, faces = mixed_cage()
    return pts, [f for i, f in enumerate(faces) if i != 1]


CAGES = {"mixed": mixed_cage, "open_prism": open_prism, "grid": lambda: open_grid(6, 5),
         "cube": lambda: (CUBE_POINTS, CUBE_FACES), "torus": lambda: torus(4, 5)}


def with_knots(pts, faces, values, **kw):
    """A cage with one interval per edge from ``values`` (array over the cage's edges)."""
    c = Cage(pts, faces, **kw)
    return Cage(pts, faces, knots={tuple(e): float(v) for e, v in zip(c.edges.tolist(), values)},
                **kw)


def random_knots(pts, faces, seed, zeros=0.0, **kw):
    rng = np.random.default_rng(seed)
    n = Cage(pts, faces).n_edges
    k = rng.uniform(0.2, 3.0, n)
    k[rng.random(n) < zeros] = 0.0
    return with_knots(pts, faces, k, **kw)


# ---- equal intervals: Catmull-Clark ----------------------------------------------------------
@pytest.mark.parametrize("name", sorted(CAGES))
@pytest.mark.parametrize("d", [0.37, 5.0])
@pytest.mark.parametrize("boundary", ["edge-only", "edge-and-corner"])
def test_equal_intervals_are_catmull_clark(name, d, boundary):
    pts, faces = CAGES[name]()
    ref = CC.refine(Cage(pts, faces, boundary=boundary), 3).points
    cage = with_knots(pts, faces, np.full(Cage(pts, faces).n_edges, d), boundary=boundary)
    got = NC.refine(cage, 3).points
    assert np.abs(got - ref).max() < 1e-12
    a = CC.refine(Cage(pts, faces, boundary=boundary), 2, limit=True)
    b = NC.refine(Cage(pts, faces, boundary=boundary, default_knot=d), 2, limit=True)
    assert np.abs(a.points - b.points).max() < 1e-11
    # normals: the same at interior and regular boundary vertices (two faces); elsewhere on a
    # boundary the across tangent is an approximation in both schemes, not the same one
    t = b.topology
    keep = ~t.boundary_vertex_mask | (t.vertex_face_count == 2)
    assert np.abs(a.normals[keep] - b.normals[keep]).max() < 1e-9


# ---- grids: bicubic knot insertion -----------------------------------------------------------
M = 12


def knot_vector(d):
    """Cubic knots of control points joined by edges of intervals ``d``: vertex k at
    ``sum(d[:k])``, edge k is the knot interval ``[t_{k+2}, t_{k+3}]``."""
    t = np.concatenate([[0.0], np.cumsum(d)])
    return np.concatenate([[t[0] - 2.0, t[0] - 1.0], t, [t[-1] + 1.0, t[-1] + 2.0]])


def tensor_eval(net, tu, tv, u, v, du=0, dv=0):
    Bu = BSpline(tu, np.eye(net.shape[0]), 3)
    Bv = BSpline(tv, np.eye(net.shape[1]), 3)
    Bu = Bu.derivative(du) if du else Bu
    Bv = Bv.derivative(dv) if dv else Bv
    return np.einsum("pi,pj,ijc->pc", Bu(u), Bv(v), net)


def grid_net(du, dv, seed=0, height=None, spaced=True):
    """A grid cage with column intervals ``du`` and row intervals ``dv`` (its points spaced like
    the intervals, or unit-spaced)."""
    rng = np.random.default_rng(seed)
    X = np.concatenate([[0.0], np.cumsum(du)]) if spaced else np.arange(len(du) + 1.0)
    Y = np.concatenate([[0.0], np.cumsum(dv)]) if spaced else np.arange(len(dv) + 1.0)
    m, n = len(X), len(Y)
    xx, yy = np.meshgrid(X, Y, indexing="ij")
    zz = (np.sin(xx) * np.cos(0.7 * yy) + 0.3 * rng.standard_normal(xx.shape)) if height is None \
        else height(xx, yy)
    pts = np.stack([xx, yy, zz], -1).reshape(-1, 3)
    G = np.arange(m * n).reshape(m, n)
    faces = [(G[i, j], G[i + 1, j], G[i + 1, j + 1], G[i, j + 1])
             for i in range(m - 1) for j in range(n - 1)]
    knots = {}
    for i in range(m - 1):
        for j in range(n):
            knots[(G[i, j], G[i + 1, j])] = du[i]
    for i in range(m):
        for j in range(n - 1):
            knots[(G[i, j], G[i, j + 1])] = dv[j]
    return Cage(pts, faces, knots=knots), G


def refined_grid(t, G):
    """Grid indices of the quad-split child of a grid with indices ``G`` (topology ``t``)."""
    nv, ne = t.n_vertices, t.n_edges
    m, n = G.shape
    H = np.empty((2 * m - 1, 2 * n - 1), dtype=np.int64)
    H[0::2, 0::2] = G
    H[1::2, 0::2] = nv + t.edge_lookup(np.stack([G[:-1].ravel(), G[1:].ravel()], 1)).reshape(m - 1, n)
    H[0::2, 1::2] = nv + t.edge_lookup(np.stack([G[:, :-1].ravel(), G[:, 1:].ravel()],
                                                1)).reshape(m, n - 1)
    he = {(a, b): h for h, (a, b) in enumerate(zip(t.face_indices.tolist(), t.he_tip.tolist()))}
    F = np.array([[t.he_face[he[(int(G[i, j]), int(G[i + 1, j]))]] for j in range(n - 1)]
                  for i in range(m - 1)])
    H[1::2, 1::2] = nv + ne + F
    return H


def grid_intervals(cage, G):
    """Column and row intervals of a grid cage, read from its edges (checked constant)."""
    k = cage.edge_knot()
    t = cage.topology
    du = k[t.edge_lookup(np.stack([G[:-1].ravel(), G[1:].ravel()], 1))].reshape(G.shape[0] - 1, -1)
    dv = k[t.edge_lookup(np.stack([G[:, :-1].ravel(), G[:, 1:].ravel()], 1))].reshape(G.shape[0], -1)
    assert np.allclose(du, du[:, :1], rtol=0, atol=1e-14), "not a tensor-product net"
    assert np.allclose(dv, dv[:1, :], rtol=0, atol=1e-14), "not a tensor-product net"
    return du[:, 0], dv[0]


@pytest.mark.parametrize("zeros", [False, True])
def test_grid_refinement_is_bicubic_knot_insertion(zeros):
    rng = np.random.default_rng(3)
    du, dv = rng.uniform(0.3, 2.0, M - 1), rng.uniform(0.3, 2.0, M - 1)
    if zeros:
        du[5] = 0.0                     # a double knot in u
        dv[4] = dv[5] = 0.0             # a triple knot in v
    cage, G = grid_net(du, dv)
    tu, tv = knot_vector(du), knot_vector(dv)
    # the interior of the grid: away from the boundary rules
    u = rng.uniform(tu[7], tu[-8], 300)
    v = rng.uniform(tv[7], tv[-8], 300)
    ref = tensor_eval(cage.points[G], tu, tv, u, v)
    cur = cage
    for level in (1, 2, 3):
        G = refined_grid(cur.topology, G)
        cur = NC.refine(cur, 1)
        ru, rv = grid_intervals(cur, G)
        assert np.allclose(np.cumsum(ru), np.cumsum(np.repeat(du / 2 ** level, 2 ** level)))
        got = tensor_eval(cur.points[G], knot_vector(ru), knot_vector(rv), u, v)
        assert np.abs(got - ref).max() < 1e-10, level
        if zeros:
            # the triple knot: the crease row and its two neighbours coincide (no vertex is left
            # behind on the crease, which the thesis' V' = V guard would do)
            r = 5 * 2 ** level
            net = cur.points[G]
            assert np.abs(net[:, r - 1] - net[:, r]).max() < 1e-12
            assert np.abs(net[:, r + 1] - net[:, r]).max() < 1e-12


@pytest.mark.parametrize("zeros", [False, True])
def test_regular_limit_points_and_normals_are_the_bicubic(zeros):
    """The closed-form tensor-product limit (compiled, every interior valence-4 vertex of a
    tensor-product net) against scipy's B-spline of the net, with a double knot in u and a
    triple knot in v when ``zeros`` (normals there only where the surface is C1)."""
    rng = np.random.default_rng(4)
    du, dv = rng.uniform(0.3, 2.0, M - 1), rng.uniform(0.3, 2.0, M - 1)
    if zeros:
        du[5] = 0.0                     # a double knot in u
        dv[4] = dv[5] = 0.0             # a triple knot in v
    cage, G = grid_net(du, dv, seed=1)
    tu, tv = knot_vector(du), knot_vector(dv)
    H = refined_grid(cage.topology, G)
    out = NC.refine(cage, 1, limit=True)
    X = np.concatenate([[0.0], np.cumsum(du)])
    Y = np.concatenate([[0.0], np.cumsum(dv)])
    U = np.empty(2 * M - 1)
    U[0::2], U[1::2] = X, 0.5 * (X[:-1] + X[1:])
    V = np.empty(2 * M - 1)
    V[0::2], V[1::2] = Y, 0.5 * (Y[:-1] + Y[1:])
    inner = np.arange(6, 2 * M - 7)
    I, J = np.meshgrid(inner, inner, indexing="ij")
    u, v = U[I.ravel()], V[J.ravel()]
    ids = H[I.ravel(), J.ravel()]
    net = cage.points[G]
    assert np.abs(out.points[ids] - tensor_eval(net, tu, tv, u, v)).max() < 1e-12
    n = np.cross(tensor_eval(net, tu, tv, u, v, du=1), tensor_eval(net, tu, tv, u, v, dv=1))
    smooth = np.abs(v - Y[5]) > 1e-12 if zeros else np.ones(len(v), dtype=bool)   # the C0 line
    n[smooth] /= np.linalg.norm(n[smooth], axis=1, keepdims=True)
    assert smooth.sum() >= 66
    assert np.abs(out.normals[ids][smooth] - n[smooth]).max() < 1e-9


# ---- the 1-D rules -------------------------------------------------------------------------
def periodic_eval(poly, d, u):
    """Closed cubic B-spline of polygon ``poly`` with interval ``d[i]`` on edge ``P_i P_{i+1}``
    at parameters ``u`` in ``[0, sum d)`` (vertex i at ``sum d[:i]``), by scipy."""
    m = len(poly)
    tau = np.concatenate([[0.0], np.cumsum(np.tile(d, 3))]) - d.sum()   # vertex -m .. 2m
    ctrl = np.vstack([poly[-1:], poly, poly[:2]])                         # P_{-1} .. P_{m+1}
    # control point k (= P_{k-1}) sits at knot t_{k+2} = tau(k - 1): t_j = tau(j - 3)
    t = tau[m - 3: m - 3 + len(ctrl) + 4]
    return BSpline(t, ctrl, 3)(u)


@pytest.mark.parametrize("pattern", ["positive", "double", "triple", "two-triples"])
def test_curve_rules_are_knot_insertion(pattern):
    rng = np.random.default_rng(11)
    m = 9
    P = rng.standard_normal((m, 3))
    d = rng.uniform(0.3, 2.0, m)
    if pattern == "double":
        d[3] = 0.0
    elif pattern == "triple":
        d[3] = d[4] = 0.0
    elif pattern == "two-triples":
        d[1] = d[2] = d[6] = d[7] = 0.0
    u = rng.uniform(0.0, d.sum(), 400)
    ref = periodic_eval(P, d, u)
    pts, iv = P, d
    for level in (1, 2, 3):
        pts, iv = ncmod.refine_closed_curve(pts, iv)
        assert np.isfinite(pts).all()
        assert np.abs(periodic_eval(pts, iv, u) - ref).max() < 1e-10, level


def test_boundary_follows_the_curve_rule():
    pts, faces = open_grid(6, 5, seed=2)
    cage = random_knots(pts, faces, seed=5, zeros=0.2)
    start = int(np.flatnonzero(cage.topology.boundary_vertex_mask)[0])
    loop = boundary_loop(cage.face_offsets, cage.face_indices, start)
    k = cage.edge_knot()
    d = k[cage.topology.edge_lookup(np.stack([loop, np.roll(loop, -1)], 1))]
    poly, iv = cage.points[loop], d
    cur = cage
    for _ in range(2):
        cur = NC.refine(cur, 1)
        poly, iv = ncmod.refine_closed_curve(poly, iv)
        got = boundary_loop(cur.face_offsets, cur.face_indices, start)
        assert np.abs(cur.points[got] - poly).max() < 1e-12
        kk = cur.edge_knot()[cur.topology.edge_lookup(np.stack([got, np.roll(got, -1)], 1))]
        assert np.allclose(kk, iv)


def test_corners_are_pinned_and_interpolated():
    pts, faces = open_grid(5, 4, seed=1)
    cage = random_knots(pts, faces, seed=2, boundary="edge-and-corner")
    corner = np.flatnonzero(cage.topology.vertex_face_count == 1)
    out = NC.refine(cage, 2, limit=True)
    assert np.abs(out.points[corner] - pts[corner]).max() < 1e-14


# ---- zero intervals: features ----------------------------------------------------------------
def face_normal(P, G, i, j):
    """Unit normal of grid face (i, j) from its diagonals."""
    n = np.cross(P[G[i + 1, j + 1]] - P[G[i, j]], P[G[i, j + 1]] - P[G[i + 1, j]])
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def angle(a, b):
    return np.arccos(np.clip((a * b).sum(-1), -1.0, 1.0))


def feature_jumps(zero_columns, levels=(2, 3, 4)):
    """Normal jump across the zero-interval line (between the faces just outside it) and the
    largest jump across a regular column, per level, on a tent-shaped grid."""
    du = np.ones(12)
    dv = np.ones(8)
    du[list(zero_columns)] = 0.0
    ridge = 6.0
    cage, G = grid_net(du, dv, height=lambda x, y: 2.0 - 0.8 * np.abs(x - ridge) + 0.04 * (x - ridge) ** 2
                       + 0.3 * np.sin(0.8 * y),
                       spaced=False)
    lo, hi = min(zero_columns), max(zero_columns) + 1       # cage columns bounding the line
    cur, out = cage, []
    for level in range(1, max(levels) + 1):
        G = refined_grid(cur.topology, G)
        cur = NC.refine(cur, 1)
        if level not in levels:
            continue
        s = 2 ** level
        rows = np.arange(G.shape[1] // 4, 3 * G.shape[1] // 4)
        P = cur.points
        jump = angle(face_normal(P, G, lo * s - 1, rows), face_normal(P, G, hi * s, rows)).max()
        c = 3 * s                                           # a regular column
        smooth = angle(face_normal(P, G, c - 1, rows), face_normal(P, G, c, rows)).max()
        out.append((jump, smooth))
    return np.array(out)


def test_two_adjacent_zero_intervals_make_a_C0_crease():
    j = feature_jumps((5, 6))             # triple knot at cage column 6: the ridge is kept
    jump, smooth = j[:, 0], j[:, 1]
    assert (jump > 1.0).all() and abs(jump[-1] - jump[-2]) < 0.05 * jump[-1]
    assert (smooth[1:] < 0.6 * smooth[:-1]).all() and smooth[-1] < 0.02


def test_one_zero_interval_is_a_C1_double_knot():
    j = feature_jumps((6,))
    jump, smooth = j[:, 0], j[:, 1]
    assert (jump[1:] < 0.6 * jump[:-1]).all() and jump[-1] < 0.1
    assert (smooth[1:] < 0.6 * smooth[:-1]).all()


def test_zero_intervals_persist():
    pts, faces = mixed_cage()
    cage = random_knots(pts, faces, seed=3, zeros=0.3)
    zero = cage.edge_knot() == 0
    child = NC.refine(cage, 1)
    k = child.edge_knot()
    ne = cage.n_edges
    assert (k[0:2 * ne:2][zero] == 0).all() and (k[1:2 * ne:2][zero] == 0).all()


# ---- intervals carried, options, errors ------------------------------------------------------
def test_refined_cage_carries_its_intervals():
    pts, faces = mixed_cage()
    cage = random_knots(pts, faces, seed=7, zeros=0.2)
    two = NC.refine(cage, 2)
    again = NC.refine(NC.refine(cage, 1), 1)
    assert np.array_equal(two.points, again.points)
    assert np.array_equal(two.edge_knots, again.edge_knots)
    one = NC.refine(cage, 1)
    kn = one.knots
    t = cage.topology
    # edge 2e, 2e+1 halves; edge point -> face point: (prev + next) / 4
    e = 3
    a, b = one.edges[2 * e]
    assert kn[(a, b)] == kn[(b, a)] == pytest.approx(cage.edge_knot()[e] / 2)
    h = 5
    c, dd = one.edges[2 * t.n_edges + h]
    k = cage.edge_knot()
    assert kn[(c, dd)] == pytest.approx((k[t.he_edge[t.he_prev[h]]] + k[t.he_edge[t.he_next[h]]]) / 4)


def test_inconsistent_intervals_are_rejected():
    pts, faces = CUBE_POINTS, CUBE_FACES
    cage = Cage(pts, faces, knots={(0, 1): 1.0, (1, 0): 2.0})
    with pytest.raises(CageError):
        NC.refine(cage, 1)
    with pytest.raises(CageError):
        make_subdivider("nurss-cubic", knot_update="halve")
    with pytest.raises(CageError):
        Cage(pts, faces, knots={(0, 1): -1.0})


def test_sharpness_is_ignored_with_a_warning():
    with pytest.warns(UserWarning):
        NC.refine(Cage(CUBE_POINTS, CUBE_FACES, sharpness={(0, 1): 2.0}), 1)


# ---- limit masks away from tensor-product nets -----------------------------------------------
@pytest.mark.parametrize("tolerance", [None, 1e-11])
def test_limit_at_extraordinary_vertices_matches_deeper_refinement(tolerance, monkeypatch):
    """The local refinement of the limit masks agrees with real refinement: the limit computed
    now and after 3 more levels, and the vertices converge to it. (The masks refine the ring
    until the non-stationarity left is below ``LIMIT_TOLERANCE`` of its size.)"""
    if tolerance is not None:
        monkeypatch.setattr(ncmod, "LIMIT_TOLERANCE", tolerance)
    tol = ncmod.LIMIT_TOLERANCE
    pts, faces = mixed_cage()
    cage = random_knots(pts, faces, seed=2, zeros=0.15)
    c1 = NC.refine(cage, 1)
    size = cage.bounding_size()
    nv = c1.n_vertices
    lim1 = NC.refine(c1, 0, limit=True)
    lim4 = NC.refine(c1, 3, limit=True)
    assert np.abs(lim1.points - lim4.points[:nv]).max() < 10 * tol * size
    t = c1.topology
    k = c1.edge_knot()
    has_zero = np.zeros(nv, dtype=bool)
    has_zero[c1.edges[k == 0].ravel()] = True
    ev = (t.valence != 4) & ~has_zero
    assert ev.sum() >= 8
    assert np.abs(lim1.normals[~has_zero] - lim4.normals[:nv][~has_zero]).max() < max(1e-6, 100 * tol)
    errs = [np.abs(NC.refine(c1, m).points[:nv] - lim1.points).max() / size for m in (2, 4, 6)]
    assert errs[2] < errs[1] < errs[0] and errs[2] < 4e-3
    # normals against the deep mesh: mean normal of the faces around each vertex
    deep = NC.refine(c1, 5)
    tri = deep.triangles()
    P = deep.points
    fn = np.cross(P[tri[:, 1]] - P[tri[:, 0]], P[tri[:, 2]] - P[tri[:, 0]])
    acc = np.zeros((deep.n_vertices, 3))
    for c in range(3):
        np.add.at(acc, tri[:, c], fn)
    acc /= np.linalg.norm(acc, axis=1, keepdims=True)
    assert angle(acc[:nv][ev], lim1.normals[ev]).max() < 0.05


def test_local_ring_matrix_is_the_scheme():
    """The stationary ring rules of the limit masks are the scheme's own rules on a ring whose
    neighbours are regular (an old vertex two levels down)."""
    pts, faces = mixed_cage()
    cage = random_knots(pts, faces, seed=9, zeros=0.1)
    c2 = NC.refine(cage, 2)
    t = c2.topology
    step, _ = NC.step(c2)
    S = step.matrix().toarray()
    r_off, r_he = t.vertex_rings()
    k = c2.edge_knot()
    for v in np.flatnonzero(t.valence[:cage.n_vertices] != 4):
        R = r_he[r_off[v]:r_off[v + 1]]
        n = len(R)
        h, a, b = (k[t.he_edge[x]][None] for x in (R, t.he_next[R], t.he_next[t.he_next[R]]))
        local = ncmod._ring_matrix(ncmod._local_coefficients(h, a, b))[0]
        rows = np.concatenate([[v], c2.n_vertices + t.he_edge[R],
                               c2.n_vertices + c2.n_edges + t.he_face[R]])
        cols = np.concatenate([[v], t.he_tip[R], t.face_indices[t.he_next[t.he_next[R]]]])
        assert np.abs(S[np.ix_(rows, cols)] - local).max() < 1e-13
        assert np.abs(S[rows].sum(1) - 1).max() < 1e-12 and n == len(cols) // 2


def test_compiled_valence4_limit_is_the_ring_rules():
    """The compiled valence-4 limit rows (non-tensor rings: the local refinement of
    ``_quad_ring_limits``) are the numpy ring rules' ``l S_K .. S_1 S_0``
    (:func:`_refined_functionals`, any valence) with the same ``K`` per ring, to 1e-12."""
    pts, faces = mixed_cage()
    cage = NC.refine(random_knots(pts, faces, seed=5), 2)
    t = cage.topology
    r = ncmod._Rules(t, ncmod._edge_intervals(cage), ncmod._corners(cage))
    L, T1, T2 = (x.toarray() for x in ncmod.limit_masks_quads(cage))
    r_off, r_he = t.vertex_rings()
    vs = np.flatnonzero((np.diff(r_off) == 4) & ~t.boundary_vertex_mask)
    R = r_he[r_off[vs][:, None] + np.arange(4)]
    nR, nnR = t.he_next[R], t.he_next[t.he_next[R]]
    h, a, b = r.dh[R], r.dh[nR], r.dh[nnR]
    scale = np.maximum.reduce([h.max(1), a.max(1), b.max(1)])
    dev = (np.abs(a - np.roll(h, -1, axis=1)) + np.abs(b - h)).max(1) / scale
    assert dev.min() > 1e-3 and len(vs) > 100           # random knots: no tensor-product ring
    K = np.ceil(np.log(dev / ncmod.LIMIT_TOLERANCE) / np.log(4.0)).astype(int)
    fw = np.stack([r.face_w[R], r.face_w[nR], r.face_w[nnR], r.face_w[t.he_prev[R]]], -1)
    co0 = (fw, *r.spoke_coefficients(R), r.self_w[vs], r.vP[R], r.vF[R])
    cols = np.concatenate([vs[:, None], t.he_tip[R], t.face_indices[nnR]], axis=1)
    for k in np.unique(K):
        sel = np.flatnonzero(K == k)
        ref = ncmod._refined_functionals(h[sel], a[sel], b[sel], tuple(x[sel] for x in co0), k)
        for M_, F in zip((L, T1, T2), ref):
            got = M_[vs[sel][:, None], cols[sel]]
            assert np.abs(got - F).max() < 1e-12, k


def _sigma(ring, d, v, w):
    """sigma_v of spoke v->w: the intervals of the spokes two steps either way around v."""
    spokes = ring[v]
    j = spokes.index(w)
    n = len(spokes)
    return d[frozenset((v, spokes[(j + 2) % n]))] + d[frozenset((v, spokes[(j - 2) % n]))]


def test_one_step_is_the_spec_formulas():
    """One level on closed cages (n-gons, valences 3-5, random intervals) against SPEC 5's
    face, edge and vertex formulas evaluated point by point from the face list."""
    for pts, faces in (mixed_cage(), torus(4, 5)):
        cage = random_knots(pts, faces, seed=7)
        k = cage.edge_knot()
        d = {frozenset(map(int, e)): float(x) for e, x in zip(cage.edges, k)}
        P = cage.points
        nxt = {}                                    # (v, w) -> face, for the half-edge v->w
        for fi, f in enumerate(faces):
            for i in range(len(f)):
                nxt[(f[i], f[(i + 1) % len(f)])] = fi
        ring = {}                                   # spokes counter-clockwise
        for v in range(len(P)):
            w0 = next(w for (a_, w) in nxt if a_ == v)
            spokes, w = [], w0
            while True:
                spokes.append(w)
                f = faces[nxt[(v, w)]]
                w = f[(f.index(v) - 1) % len(f)]     # the previous corner: next spoke ccw
                if w == w0:
                    break
            ring[v] = spokes
        F = []
        for f in faces:
            n = len(f)
            side = [d[frozenset((f[i], f[(i + 1) % n]))] for i in range(n)]
            sig_o = [_sigma(ring, d, f[i], f[(i + 1) % n]) for i in range(n)]
            sig_t = [_sigma(ring, d, f[(i + 1) % n], f[i]) for i in range(n)]
            w = [(side[i] + sig_t[i] + side[i - 2] + sig_o[i - 2])
                 * (side[i - 1] + sig_o[i - 1] + side[(i + 1) % n] + sig_t[(i + 1) % n])
                 for i in range(n)]
            F.append(sum(wi * P[c] for wi, c in zip(w, f)) / sum(w))
        F = np.array(F)

        def M(v, w):
            dd, sv, sw = d[frozenset((v, w))], _sigma(ring, d, v, w), _sigma(ring, d, w, v)
            return ((dd + sw) * P[v] + (dd + sv) * P[w]) / (2 * dd + sv + sw)

        E = []
        for v, w in cage.edges:
            fl, fr = nxt[(v, w)], nxt[(w, v)]
            s = [sum(d[frozenset(e)] for e in zip(faces[x], faces[x][1:] + faces[x][:1])
                     if len({v, w} & set(e)) == 1) for x in (fl, fr)]
            al, ar = s[1] / (2 * sum(s)), s[0] / (2 * sum(s))
            E.append(al * F[fl] + ar * F[fr] + (1 - al - ar) * M(v, w))
        V = []
        for v in range(len(P)):
            sp = ring[v]
            n = len(sp)
            h = [d[frozenset((v, w))] for w in sp]
            acc, tot = np.zeros(3), 0.0
            for j in range(n):
                m_ = 0.5 * (h[j - 1] + h[(j + 1) % n]) * (h[j - 2] + h[(j + 2) % n])
                f_ = h[j - 1] * h[(j + 2) % n]
                acc += m_ * M(v, sp[j]) + f_ * F[nxt[(v, sp[j])]]
                tot += m_ + f_
            V.append((n - 3) / n * P[v] + 3 * acc / (n * tot))
        ref = np.vstack([V, E, F])
        got = NC.refine(cage, 1).points
        assert np.abs(got - ref).max() < 1e-12 * np.abs(P).max()


# ---- thesis figure 3.29 ----------------------------------------------------------------------
def test_figure_3_29_cases_build_without_nan(tmp_path):
    sys.path.insert(0, os.path.join(ROOT, "examples"))
    try:
        import nurss_figures
    finally:
        sys.path.pop(0)
    for label, panels in nurss_figures.surfaces(level=3):
        for scheme, update, out in panels:
            assert np.isfinite(out.points).all(), (label, scheme, update)
            assert out.n_vertices > 300
    lim = NC.refine(nurss_figures.cube_cage(dict(a=0.0, b=0.0, c=0.0, d=1.0)), 2, limit=True)
    assert np.isfinite(lim.points).all() and np.isfinite(lim.normals).all()
    records = nurss_figures.run(str(tmp_path), level=2)
    assert len(records) == 6 and all(os.path.getsize(r["file"]) > 1000 for r in records)
    assert all(r["finite"] for r in records)
    assert {p["knot_update"] for r in records for p in r["panels"]} == {None, "halve", "average"}
