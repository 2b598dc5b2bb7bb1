"""Quadratic NURSS (SPEC §4): Doo-Sabin with equal intervals, biquadratic knot insertion on grids
for both knot updates, the 1-D rule with double and triple knots, boundaries, zero-interval
creases, limit masks."""

import numpy as np
import pytest
from scipy.interpolate import BSpline

from SubdivWorkbench.core import Cage, CageError, make_subdivider

from .refs import boundary_loop
from .shapes import CUBE_FACES, CUBE_POINTS, mixed_cage, open_grid, torus

NQ = {u: make_subdivider("nurss-quadratic", knot_update=u) for u in ("halve", "average")}
DS = make_subdivider("doo-sabin")       # (first: the registry loads every scheme when empty)

from SubdivWorkbench.core.schemes import nurss_quadratic as nqmod  # noqa: E402

UPDATES = ["halve", "average"]


def open_prism():
    pts, faces = mixed_cage()
    return pts, [f for i, f in enumerate(faces) if i != 1]


CAGES = {"mixed": mixed_cage, "open_prism": open_prism, "grid": lambda: open_grid(6, 5),
         "cube": lambda: (CUBE_POINTS, CUBE_FACES), "torus": lambda: torus(4, 5)}


def directed_knots(pts, faces, K):
    """A cage with ``K[e, 0]`` stored at ``edges[e, 0]`` and ``K[e, 1]`` at ``edges[e, 1]``."""
    c = Cage(pts, faces)
    knots = {}
    for (a, b), (x, y) in zip(c.edges.tolist(), np.asarray(K, float).tolist()):
        knots[(a, b)] = x
        knots[(b, a)] = y
    return Cage(pts, faces, knots=knots)


def random_cage(pts, faces, seed, zeros=0.0):
    rng = np.random.default_rng(seed)
    n = Cage(pts, faces).n_edges
    K = rng.uniform(0.2, 3.0, (n, 2))
    K[rng.random(K.shape) < zeros] = 0.0
    return directed_knots(pts, faces, K)


# ---- equal intervals: Doo-Sabin -------------------------------------------------------------
@pytest.mark.parametrize("name", sorted(CAGES))
@pytest.mark.parametrize("d", [0.37, 5.0])
@pytest.mark.parametrize("update", UPDATES)
def test_equal_intervals_are_doo_sabin(name, d, update):
    pts, faces = CAGES[name]()
    ref = DS.refine(Cage(pts, faces), 3).points
    cage = directed_knots(pts, faces, np.full((Cage(pts, faces).n_edges, 2), d))
    assert np.abs(NQ[update].refine(cage, 3).points - ref).max() < 1e-12
    for level in (0, 2):
        a = DS.refine(Cage(pts, faces), level, limit=True)
        b = NQ[update].refine(Cage(pts, faces, default_knot=d), level, limit=True)
        assert np.abs(a.points - b.points).max() < 1e-12
        assert np.abs(a.normals - b.normals).max() < 1e-9


# ---- grids: biquadratic knot insertion -------------------------------------------------------
def knot_vector(d, start=0.0):
    """Quadratic knots of control points with intervals ``d``: point k's interval is
    ``[t_{k+1}, t_{k+2}]``, starting at ``start``."""
    t = start + np.concatenate([[0.0], np.cumsum(d)])
    return np.concatenate([[t[0] - 1.0], t, [t[-1] + 1.0]])


def tensor_eval(net, tu, tv, u, v, du=0, dv=0):
    Bu = BSpline(tu, np.eye(net.shape[0]), 2)
    Bv = BSpline(tv, np.eye(net.shape[1]), 2)
    Bu = Bu.derivative(du) if du else Bu
    Bv = Bv.derivative(dv) if dv else Bv
    return np.einsum("pi,pj,ijc->pc", Bu(u), Bv(v), net)


def grid_cage(du, dv, seed=0, height=None, spaced=True):
    """A grid of control points; point (i, j) carries ``du[i]`` on its edges along u and
    ``dv[j]`` along v (at its own end of each edge)."""
    rng = np.random.default_rng(seed)
    X = np.cumsum(du) if spaced else np.arange(len(du), dtype=float)
    Y = np.cumsum(dv) if spaced else np.arange(len(dv), dtype=float)
    m, n = len(X), len(Y)
    xx, yy = np.meshgrid(X, Y, indexing="ij")
    zz = (np.sin(xx) * np.cos(0.7 * yy) + 0.3 * rng.standard_normal(xx.shape)) if height is None \
        else height(xx, yy)
    pts = np.stack([xx, yy, zz], -1).reshape(-1, 3)
    G = np.arange(m * n).reshape(m, n)
    faces = [(G[i, j], G[i + 1, j], G[i + 1, j + 1], G[i, j + 1])
             for i in range(m - 1) for j in range(n - 1)]
    knots = {}
    for i in range(m):
        for j in range(n):
            for a, b in ((i + 1, j), (i - 1, j)):
                if 0 <= a < m:
                    knots[(G[i, j], G[a, b])] = du[i]
            for a, b in ((i, j + 1), (i, j - 1)):
                if 0 <= b < n:
                    knots[(G[i, j], G[a, b])] = dv[j]
    return Cage(pts, faces, knots=knots), G


def refined_grid(t, G):
    """The interior grid of the dual child: the new corners of the grid's faces."""
    he = {(a, b): h for h, (a, b) in enumerate(zip(t.face_indices.tolist(), t.he_tip.tolist()))}
    m, n = G.shape
    H = np.empty((2 * (m - 1), 2 * (n - 1)), dtype=np.int64)
    for i in range(m - 1):
        for j in range(n - 1):
            a, b, c, d = int(G[i, j]), int(G[i + 1, j]), int(G[i + 1, j + 1]), int(G[i, j + 1])
            H[2 * i, 2 * j], H[2 * i + 1, 2 * j] = he[(a, b)], he[(b, c)]
            H[2 * i + 1, 2 * j + 1], H[2 * i, 2 * j + 1] = he[(c, d)], he[(d, a)]
    return H


def grid_intervals(cage, G):
    """Per-point intervals of a grid cage along u and v, read from its edges (checked to be a
    tensor-product net: every point carries one value per direction, constant per column/row)."""
    K = cage.resolved_knots()
    t = cage.topology

    def at(a, b):
        e = t.edge_lookup(np.stack([a.ravel(), b.ravel()], 1))
        return np.where(t.edge_vertices[e, 0] == a.ravel(), K[e, 0], K[e, 1]).reshape(a.shape)

    fwd_u, back_u = at(G[:-1], G[1:]), at(G[1:], G[:-1])
    fwd_v, back_v = at(G[:, :-1], G[:, 1:]), at(G[:, 1:], G[:, :-1])
    du = np.concatenate([fwd_u, back_u[-1:]], 0)
    dv = np.concatenate([fwd_v, back_v[:, -1:]], 1)
    assert np.allclose(du[1:-1], back_u[:-1]) and np.allclose(dv[:, 1:-1], back_v[:, :-1])
    assert np.allclose(du, du[:, :1]) and np.allclose(dv, dv[:1, :])
    return du[:, 0], dv[0]


@pytest.mark.parametrize("update", UPDATES)
@pytest.mark.parametrize("zeros", [False, True])
def test_grid_refinement_is_biquadratic_knot_insertion(update, zeros):
    rng = np.random.default_rng(5)
    M = 10
    du, dv = rng.uniform(0.3, 2.0, M), rng.uniform(0.3, 2.0, M)
    if zeros:
        du[4] = 0.0                     # double knots: C0 lines
        dv[6] = 0.0
    cage, G = grid_cage(du, dv)
    tu, tv = knot_vector(du), knot_vector(dv)
    u, v = rng.uniform(tu[3], tu[-4], 300), rng.uniform(tv[3], tv[-4], 300)
    ref = tensor_eval(cage.points[G], tu, tv, u, v)
    cur, su, sv = cage, 0.0, 0.0
    for level in (1, 2, 3):
        G = refined_grid(cur.topology, G)
        cur = NQ[update].refine(cur, 1)
        ru, rv = grid_intervals(cur, G)
        su, sv = su + ru[0], sv + rv[0]         # the first new point: second half of the first
        got = tensor_eval(cur.points[G], knot_vector(ru, su), knot_vector(rv, sv), u, v)
        assert np.abs(got - ref).max() < 1e-10, level


def test_regular_limit_points_and_normals_are_the_biquadratic():
    rng = np.random.default_rng(6)
    M = 9
    du, dv = rng.uniform(0.3, 2.0, M), rng.uniform(0.3, 2.0, M)
    cage, G = grid_cage(du, dv, seed=2)
    tu, tv = knot_vector(du), knot_vector(dv)
    out = NQ["halve"].refine(cage, 0, limit=True)
    # vertex (i, j): the middle of its two intervals
    cu = np.concatenate([[0.0], np.cumsum(du)])[:-1] + du / 2
    cv = np.concatenate([[0.0], np.cumsum(dv)])[:-1] + dv / 2
    I, J = np.meshgrid(np.arange(1, M - 1), np.arange(1, M - 1), indexing="ij")
    u, v, ids = cu[I.ravel()], cv[J.ravel()], G[I.ravel(), J.ravel()]
    net = cage.points[G]
    assert np.abs(out.points[ids] - tensor_eval(net, tu, tv, u, v)).max() < 1e-12
    n = np.cross(tensor_eval(net, tu, tv, u, v, du=1), tensor_eval(net, tu, tv, u, v, dv=1))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    assert np.abs(out.normals[ids] - n).max() < 1e-9


# ---- the 1-D rule ----------------------------------------------------------------------------
def periodic_eval(poly, d, u, start=0.0):
    """Closed quadratic B-spline of polygon ``poly`` with interval ``d[i]`` at point i, point 0's
    interval starting at ``start``; at parameters ``u`` in ``[start, start + sum d)``."""
    m = len(poly)
    tau = start + np.concatenate([[0.0], np.cumsum(np.tile(d, 3))]) - d.sum()
    ctrl = np.vstack([poly[-1:], poly, poly[:1]])            # P_{-1} .. P_m
    t = tau[m - 2: m - 2 + len(ctrl) + 3]                    # t_j = tau(j - 2)
    return BSpline(t, ctrl, 2)(u)


@pytest.mark.parametrize("pattern", ["positive", "double", "triple"])
def test_curve_rule_is_knot_insertion(pattern):
    rng = np.random.default_rng(12)
    m = 9
    P = rng.standard_normal((m, 3))
    d = rng.uniform(0.3, 2.0, m)
    if pattern == "double":
        d[3] = 0.0
    elif pattern == "triple":
        d[3] = d[4] = 0.0
    u = rng.uniform(0.0, d.sum(), 400)
    ref = periodic_eval(P, d, u)
    pts, iv, start = P, d, 0.0
    for level in (1, 2, 3):
        pts, iv = nqmod.refine_closed_curve(pts, iv)
        start += iv[0]
        assert np.isfinite(pts).all()
        w = np.where(u < start, u + d.sum(), u)
        assert np.abs(periodic_eval(pts, iv, w, start) - ref).max() < 1e-10, level


def test_boundary_follows_the_curve_rule():
    pts, faces = open_grid(6, 5, seed=2)
    rng = np.random.default_rng(3)
    per_vertex = rng.uniform(0.2, 2.0, len(pts))
    per_vertex[[0, 7]] = 0.0
    c = Cage(pts, faces)
    K = per_vertex[c.edges]                         # each vertex: one value on all its edges
    cage = directed_knots(pts, faces, K)
    start = int(np.flatnonzero(cage.topology.boundary_vertex_mask)[0])
    loop = boundary_loop(cage.face_offsets, cage.face_indices, start)
    poly, iv = nqmod.refine_closed_curve(cage.points[loop], per_vertex[loop])
    child = NQ["halve"].refine(cage, 1)
    t = cage.topology
    bh = np.flatnonzero(t.he_twin < 0)
    first = np.flatnonzero((t.face_indices[bh] == loop[0]) & (t.he_tip[bh] == loop[1]))[0]
    got = boundary_loop(child.face_offsets, child.face_indices, t.n_halfedges + 2 * int(first))
    assert np.abs(child.points[got] - poly).max() < 1e-12
    # and the next level again, from the intervals the child carries
    K1 = child.resolved_knots()
    e = child.topology.edge_lookup(np.stack([got, np.roll(got, -1)], 1))
    at = np.where(child.edges[e, 0] == np.array(got), K1[e, 0], K1[e, 1])
    assert np.allclose(at, iv)
    poly2, _ = nqmod.refine_closed_curve(poly, iv)
    two = NQ["halve"].refine(child, 1)
    bh1 = np.flatnonzero(child.topology.he_twin < 0)
    f1 = np.flatnonzero((child.topology.face_indices[bh1] == got[0])
                        & (child.topology.he_tip[bh1] == got[1]))[0]
    got2 = boundary_loop(two.face_offsets, two.face_indices,
                         child.topology.n_halfedges + 2 * int(f1))
    assert np.abs(two.points[got2] - poly2).max() < 1e-12


# ---- knot updates and options ----------------------------------------------------------------
def test_knot_update_rules():
    pts, faces = mixed_cage()
    cage = random_cage(pts, faces, seed=4)
    t = cage.topology
    ko, kt = nqmod.directed_intervals(t, cage.resolved_knots())
    nxt, prv = t.he_next, t.he_prev
    for update in UPDATES:
        kn = NQ[update].refine(cage, 1).knots
        for h in range(0, t.n_halfedges, 3):
            # F-face edge of corner h to the next corner: d_{i,i+1}/2 at h, d_{i+1,i}/2 there
            assert kn[(h, int(nxt[h]))] == pytest.approx(ko[h] / 2)
            assert kn[(int(nxt[h]), h)] == pytest.approx(kt[h] / 2)
            tw = t.he_twin[h]
            if tw < 0:
                continue
            other = int(nxt[tw])        # the corner of the same vertex across edge(h)
            if update == "halve":       # eq. 3.15: crossing e+ gets d_{i,i-1}/2
                want = kt[prv[h]] / 2
            else:                       # eq. 3.16: (d(e-) + d(e+'))/4, e+' = the spoke after
                want = (kt[prv[h]] + ko[other]) / 4
            assert kn[(h, other)] == pytest.approx(want)


def test_options():
    with pytest.raises(CageError):
        make_subdivider("nurss-quadratic", knot_update="double")
    with pytest.raises(CageError):
        make_subdivider("nurss-quadratic", foo=1)
    assert make_subdivider("nurss-quadratic").knot_update == "halve"
    pts, faces = mixed_cage()
    cage = random_cage(pts, faces, seed=1)
    a, b = NQ["halve"].refine(cage, 2).points, NQ["average"].refine(cage, 2).points
    assert np.abs(a - b).max() > 1e-3          # the option matters off a tensor-product net


@pytest.mark.parametrize("update", UPDATES)
def test_refined_cage_carries_its_intervals(update):
    pts, faces = open_prism()
    cage = random_cage(pts, faces, seed=8, zeros=0.2)
    two = NQ[update].refine(cage, 2)
    again = NQ[update].refine(NQ[update].refine(cage, 1), 1)
    assert np.array_equal(two.points, again.points)
    assert np.array_equal(two.edge_knots, again.edge_knots)
    assert not np.isnan(two.edge_knots).any()


# ---- zero intervals: a C0 crease ---------------------------------------------------------------
def angle(a, b):
    return np.arccos(np.clip((a * b).sum(-1), -1.0, 1.0))


def face_normal(P, G, i, j):
    n = np.cross(P[G[i + 1, j + 1]] - P[G[i, j]], P[G[i, j + 1]] - P[G[i + 1, j]])
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


@pytest.mark.parametrize("update", UPDATES)
def test_one_zero_interval_makes_a_C0_crease(update):
    du, dv = np.ones(13), np.ones(9)
    du[6] = 0.0                          # column 6: a double knot, the ridge is interpolated
    cage, G = grid_cage(du, dv, spaced=False,
                        height=lambda x, y: 2.0 - 0.8 * np.abs(x - 6) + 0.04 * (x - 6) ** 2
                        + 0.3 * np.sin(0.8 * y))
    cur, jumps, smooth = cage, [], []
    for _level in (1, 2, 3, 4):
        G = refined_grid(cur.topology, G)
        cur = NQ[update].refine(cur, 1)
        ru, _ = grid_intervals(cur, G)
        zero = np.flatnonzero(ru == 0)                       # the crease columns
        lo, hi = zero.min(), zero.max()
        rows = np.arange(G.shape[1] // 4, 3 * G.shape[1] // 4)
        P = cur.points
        jumps.append(angle(face_normal(P, G, lo - 1, rows), face_normal(P, G, hi, rows)).max())
        c = G.shape[0] // 4                                  # a regular column
        smooth.append(angle(face_normal(P, G, c - 1, rows), face_normal(P, G, c, rows)).max())
        assert np.abs(P[G[lo]] - P[G[hi]]).max() < 1e-12    # the crease columns coincide
    jumps, smooth = np.array(jumps), np.array(smooth)
    assert (jumps[1:] > 1.0).all() and abs(jumps[-1] - jumps[-2]) < 0.05 * jumps[-1]
    assert (smooth[2:] < 0.6 * smooth[1:-1]).all() and smooth[-1] < 0.02


# ---- limit masks off tensor-product nets -------------------------------------------------------
@pytest.mark.parametrize("update", UPDATES)
def test_limit_at_extraordinary_points(update):
    """The limit of a vertex is where its V-face one level down converges: its F-face chain's
    corners and centroid approach it (geometrically), and the normal is the chain's."""
    pts, faces = mixed_cage()
    cage = random_cage(pts, faces, seed=3, zeros=0.1)
    lim = NQ[update].refine(cage, 0, limit=True)
    size = cage.bounding_size()
    g = cage.n_faces + cage.n_edges + np.arange(cage.n_vertices)    # V-faces at level 1
    errs, normals = [], []
    for m in (3, 5, 7):
        deep = NQ[update].refine(cage, m)
        fo, fi = deep.face_offsets, deep.face_indices
        corners = [deep.points[fi[fo[x]:fo[x + 1]]] for x in g]
        cen = np.array([c.mean(0) for c in corners])
        spread = np.array([np.linalg.norm(c - l, axis=1).max()
                           for c, l in zip(corners, lim.points)])
        errs.append((np.abs(cen - lim.points).max() / size, spread.max() / size))
        nn = np.array([np.cross(c - c.mean(0), np.roll(c, -1, 0) - c.mean(0)).sum(0)
                       for c in corners])
        normals.append(angle(nn / np.linalg.norm(nn, axis=1, keepdims=True), lim.normals).max())
    errs = np.array(errs)
    assert (errs[1:] < 0.6 * errs[:-1]).all() and errs[-1, 0] < 5e-3
    assert max(normals) < 0.03


def test_stationary_face_matrix():
    """The premise of the limit masks: a face's matrix (eq. 3.13) is the same at every level,
    because F-face edges keep their intervals halved (both updates)."""
    pts, faces = mixed_cage()
    cage = random_cage(pts, faces, seed=5)
    for update in UPDATES:
        cur = cage
        c0 = nqmod.corner_products(cur.topology,
                                   *nqmod.directed_intervals(cur.topology, cur.resolved_knots()))
        for k in (1, 2, 3):
            cur = NQ[update].refine(cur, 1)
            t = cur.topology
            ck = nqmod.corner_products(t, *nqmod.directed_intervals(t, cur.resolved_knots()))
            f0 = cage.topology.face_offsets
            for f in range(cage.n_faces):      # F-face f keeps id f, corners in the same order
                a = c0[f0[f]:f0[f + 1]]
                b = ck[t.face_offsets[f]:t.face_offsets[f + 1]]
                assert np.allclose(b * 4 ** k, a)


@pytest.mark.parametrize("scheme", ["nurss-quadratic", "nurss-cubic"])
def test_refined_intervals_go_through_obj(scheme, tmp_path):
    """A refined cage writes its intervals (``t knot`` tags) and refines on from the file."""
    pts, faces = open_prism()
    sub = make_subdivider(scheme)
    if scheme == "nurss-cubic":
        c = Cage(pts, faces)
        rng = np.random.default_rng(6)
        cage = Cage(pts, faces, knots={tuple(e): float(v) for e, v in
                                       zip(c.edges.tolist(), rng.uniform(0, 2, c.n_edges))})
    else:
        cage = random_cage(pts, faces, seed=6, zeros=0.2)
    one = sub.refine(cage, 1)
    path = str(tmp_path / "one.obj")
    one.write(path)
    back = Cage.from_file(path)
    assert back.knots == pytest.approx(one.knots)
    a, b = sub.refine(back, 1).points, sub.refine(cage, 2).points      # (edge order may differ)
    a, b = a[np.lexsort(a.T)], b[np.lexsort(b.T)]
    assert np.abs(a - b).max() < 1e-12
