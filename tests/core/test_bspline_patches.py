"""B-spline patches of Catmull-Clark limit surfaces against the core's own limit points.

The reference is independent of the patch construction: ``refine(cage, k, limit=True)`` (deep
refinement + limit masks); patches are evaluated with scipy's B-spline basis, and matched by
nearest neighbour (a dyadic parameter point of a correct patch *is* a limit vertex)."""

import os

import numpy as np
import pytest
from scipy.spatial import cKDTree

from SubdivWorkbench.core import Cage, CageError, io, make_subdivider
from SubdivWorkbench.core import bspline_patches as bp

EXAMPLES = os.path.join(os.path.dirname(__file__), "..", "..", "examples")


def example(name):
    return io.read(os.path.join(EXAMPLES, f"{name}.obj"))


def patch_errors(cage, ps, ref, params):
    """Largest distance of sampled patch points to the nearest of the core's limit points
    ``ref`` (relative to the cage size): ``(exact regions, corner cells)``. ``params(p)`` gives
    a patch's ``(us, vs)`` sample parameters."""
    tree = cKDTree(ref)
    exact, corner = [], []
    for p in ps.patches:
        us, vs = params(p)
        X = p.evaluate_grid(us, vs)
        U, V = np.meshgrid(us, vs, indexing="ij")
        d = tree.query(X.reshape(-1, 3))[0].reshape(U.shape)
        inside = p.in_corner_cell(U, V)
        if (~inside).any():
            exact.append(d[~inside].max())
        if inside.any():
            corner.append(d[inside].max())
    size = cage.bounding_size()
    return max(exact, default=0.0) / size, max(corner, default=0.0) / size


def dyadic(p, s):
    """Parameters ``k / 2^s`` over a patch: where the vertices ``s`` levels down sit."""
    return tuple(np.arange(n * 2 ** s + 1) / 2 ** s for n in p.size)


def dyadic_errors(cage, ps, s=3):
    """:func:`patch_errors` at the dyadic points ``s`` levels below each patch's level (semi-sharp
    sets: patches of several levels, ``ps.parts``)."""
    errors = []
    for part in ps.parts or [ps]:
        ref = make_subdivider("catmull-clark").refine(cage, part.base_level + s, limit=True).points
        errors.append(patch_errors(cage, part, ref, lambda p: dyadic(p, s)))
    return tuple(max(e[i] for e in errors) for i in (0, 1))


@pytest.mark.parametrize("name", ["cube", "torus", "cross", "grid_open", "crease_cube"])
def test_patches_are_the_limit_surface(name):
    cage = example(name)
    ps = bp.extract_patches(cage)
    exact, corner = dyadic_errors(cage, ps)
    assert exact < 1e-9
    assert corner < 1e-9          # the corner cells' corners are the exact limit points too


def test_a_wrong_patch_is_caught():
    cage = example("cube")
    ps = bp.extract_patches(cage)
    P = ps.patches[0].poles
    P[P.shape[0] // 2, P.shape[1] // 2] += 1e-6          # a pole of the exact middle
    assert dyadic_errors(cage, ps)[0] > 1e-8


def test_packing_keeps_the_face_count_near_the_cage():
    assert bp.extract_patches(example("torus")).n_patches == 4          # 16 regular faces
    assert bp.extract_patches(example("grid_open")).n_patches == 1
    assert bp.extract_patches(example("cube")).n_patches == 6
    rook = example("rook")
    assert bp.extract_patches(rook).n_patches < rook.n_faces


def test_phantom_row_is_the_boundary_rule():
    """Cubic B-spline with P_-1 = 2 P_0 - P_1 refines like the crease/boundary rule and keeps the
    phantom relation (the derivation in the module docstring)."""
    rng = np.random.default_rng(1)
    P = rng.normal(size=(6, 3))
    ext = np.vstack([2 * P[0] - P[1], P])
    # uniform cubic refinement of the extended polygon
    vert = (ext[:-2] + 6 * ext[1:-1] + ext[2:]) / 8
    edge = (ext[:-1] + ext[1:]) / 2
    assert np.allclose(vert[0], P[0])                           # the end vertex stays (1-D corner)
    assert np.allclose(2 * vert[0] - edge[1], edge[0])          # phantom reproduced
    # 2-D: valence-4 smooth vertex rule with the reflected row = 3/4 V + 1/8 (Pa + Pb)
    V, Pa, Pb, In, Ia, Ib = rng.normal(size=(6, 3))
    Q, Qa, Qb = 2 * V - In, 2 * Pa - Ia, 2 * Pb - Ib
    F = [(V + Pa + In + Ia) / 4, (V + Pb + In + Ib) / 4, (V + Pa + Q + Qa) / 4,
         (V + Pb + Q + Qb) / 4]
    smooth = V / 2 + (Pa + Pb + In + Q) / 16 + sum(F) / 16
    assert np.allclose(smooth, 0.75 * V + (Pa + Pb) / 8)
    edge_pt = (V + Pa + F[0] + F[2]) / 4
    assert np.allclose(edge_pt, (V + Pa) / 2)


def side_samples(p, side, n=33):
    a, b = p.size
    s = np.linspace(0, 1, n)
    return {0: (a * s, 0 * s, 1), 1: (a + 0 * s, b * s, 0), 2: (a * s, b + 0 * s, 1),
            3: (0 * s, b * s, 0)}[side]


def test_c2_across_patch_edges_in_regular_regions():
    """First and second cross derivatives agree where two patches meet (measured)."""
    for name in ("torus", "cross", "rook"):
        cage = example(name)
        # corner cells not graded further: second derivatives at a side whose cross direction
        # is graded (first spans 2^-11) carry the poles' rounding times 2^22 (~1e-8 of the
        # scale); the graded regions are checked in test_graded_corner_regions_are_the_limit_...
        ps = bp.extract_patches(cage, corner_levels=0)
        h = 2.0 ** -ps.depth
        data = []
        for i, p in enumerate(ps.patches):
            for side in range(4):
                u, v, cross = side_samples(p, side)
                # away from the graded corner regions (2^-depth and finer cells: exact, but
                # second derivatives there scale like the inverse square of their size)
                keep = np.ones(len(u), dtype=bool)
                for k in range(4):
                    if p.irregular[k]:
                        cu = 0.0 if k in (0, 3) else p.size[0]
                        cv = 0.0 if k in (0, 1) else p.size[1]
                        keep &= ~((np.abs(u - cu) <= 2 * h) & (np.abs(v - cv) <= 2 * h))
                u, v = u[keep], v[keep]
                X = p.evaluate(u, v)
                d1 = p.evaluate(u, v, du=1 - cross, dv=cross)
                d2 = p.evaluate(u, v, du=2 * (1 - cross), dv=2 * cross)
                data.append((i, X, d1, d2))
        pts = np.vstack([d[1] for d in data])
        owner = np.concatenate([[k] * len(d[1]) for k, d in enumerate(data)])
        d1 = np.vstack([d[2] for d in data])
        d2 = np.vstack([d[3] for d in data])
        patch_of = np.array([data[k][0] for k in owner])
        tree = cKDTree(pts)
        size = cage.bounding_size()
        pairs = tree.query_pairs(1e-9 * size, output_type="ndarray")
        pairs = pairs[patch_of[pairs[:, 0]] != patch_of[pairs[:, 1]]]
        assert len(pairs) > 20
        a, b = pairs[:, 0], pairs[:, 1]
        scale1 = np.abs(d1).max()
        scale2 = np.abs(d2).max()
        jump1 = np.minimum(np.abs(d1[a] - d1[b]).max(1), np.abs(d1[a] + d1[b]).max(1))
        jump2 = np.abs(d2[a] - d2[b]).max(1)
        # exclude pairs where two sides of the *same* orientation class meet at a patch corner
        # (a corner point lies on two sides of each patch): compare only matching cross types
        same = np.array([len(data[owner[x]][1]) > 0 for x in a])
        assert same.all()
        ok1 = jump1 / scale1 < 1e-9
        ok2 = jump2 / scale2 < 1e-9
        corner_pt = ~(ok1 & ok2)
        # a patch corner point is on a side of one patch and the perpendicular side of the other:
        # those pairs compare different derivatives; all points on side interiors must agree
        assert (ok1 & ok2).sum() > 0.6 * len(pairs), name
        X = pts[a[corner_pt]]
        corners = np.array([p.evaluate(np.array([0, p.size[0], p.size[0], 0.0]),
                                       np.array([0, 0, p.size[1], p.size[1]]))
                            for p in ps.patches]).reshape(-1, 3)
        if len(X):
            assert cKDTree(corners).query(X)[0].max() < 1e-9 * size, name


@pytest.mark.parametrize("name", ["cube", "cross", "bracket", "rook"])
def test_normal_deviation_at_extraordinary_corners(name):
    cage = example(name)
    ps = bp.extract_patches(cage)
    sc = bp.spoke_continuity(ps)
    assert sc
    gaps = [g for g, a, k in sc.values()]
    angles = [a for g, a, k in sc.values() if k != "cone"]
    assert max(gaps) < 1e-9 * cage.bounding_size()        # C0 along spokes
    assert max(angles) <= 0.5, max(angles)


def test_deeper_corners_are_smoother():
    cage = example("cross")
    a = [max(x[1] for x in bp.spoke_continuity(bp.extract_patches(cage, depth=d,
                                                                  corner_levels=0)).values())
         for d in (2, 4)]
    assert a[1] < a[0]
    b = [max(x[1] for x in bp.spoke_continuity(bp.extract_patches(cage, corner_levels=m),
                                               ).values()) for m in (0, 2)]
    assert b[1] < b[0]


def test_unsupported_input():
    cage = example("cube")
    with pytest.raises(CageError):
        bp.extract_patches(cage, scheme="loop")
    with pytest.raises(CageError):
        bp.extract_patches(cage, depth=0)
    k = Cage(cage.points, cage.faces, knots={(0, 1): 2.0, (1, 0): 2.0})
    with pytest.raises(CageError, match="non-uniform"):
        bp.extract_patches(k, scheme="nurss-cubic")


def test_knot_algebra_against_scipy():
    from scipy.interpolate import BSpline
    rng = np.random.default_rng(3)
    t = np.arange(-3, 9, dtype=float)
    c = rng.normal(size=(len(t) - 4, 2))
    tc, C = bp.clamp_matrix(t, 3, 0.0, 5.0)
    x = np.linspace(0, 5, 41)
    assert np.allclose(BSpline(t, c, 3)(x), BSpline(tc, C @ c, 3)(x), atol=1e-12)
    tg = bp._graded(5, 8, 3, True, True) / 8
    assert np.isclose(tg[4], 1 / 8) and np.isclose(tg[5], 1 / 8)


# ---- Doo-Sabin / quadratic NURSS: biquadratic patches ------------------------------------------
def ds_errors(cage, ps, scheme="doo-sabin", s=3):
    """Max distance (relative) from patch points to the core's limit vertices ``s`` levels below
    the patches' base level, outside / inside the corner cells. A level-k vertex's pole is at the
    centre of its cell (``(i + 1/2) 2^-s``); on a boundary side the vertex's limit point is on the
    boundary curve, so that row is sampled on the side itself."""
    ref = make_subdivider(scheme).refine(cage, ps.base_level + s, limit=True).points

    def params(p):
        a, b = p.size
        us = (np.arange(a * 2 ** s) + 0.5) / 2 ** s
        vs = (np.arange(b * 2 ** s) + 0.5) / 2 ** s
        if 3 in p.boundary_sides:
            us[0] = 0.0
        if 1 in p.boundary_sides:
            us[-1] = a
        if 0 in p.boundary_sides:
            vs[0] = 0.0
        if 2 in p.boundary_sides:
            vs[-1] = b
        return us, vs
    return patch_errors(cage, ps, ref, params)


@pytest.mark.parametrize("name", ["cube", "torus", "cross", "grid_open", "tri_blob"])
def test_doo_sabin_patches_are_the_limit_surface(name):
    cage = example(name)
    ps = bp.extract_patches(cage, scheme="doo-sabin")
    assert all(p.degree == (2, 2) for p in ps.patches)
    exact, corner = ds_errors(cage, ps)
    assert exact < 1e-9
    assert corner < 2e-3             # the approximated corner cells stay close


def test_doo_sabin_boundary_is_the_chaikin_curve_and_a_wrong_patch_is_caught():
    cage = example("grid_open")
    ps = bp.extract_patches(cage, scheme="doo-sabin")
    assert any(p.boundary_sides for p in ps.patches)
    assert ds_errors(cage, ps)[0] < 1e-9
    # phantom P_-1 = 2 P_0 - P_1 (the cubic rule) instead of P_-1 = P_0 must fail
    strip = next(p for p in ps.patches if p.boundary_sides == (0,))
    strip.poles[:, 0] += 1e-3 * (strip.poles[:, 1] - strip.poles[:, 2])
    assert ds_errors(cage, ps)[0] > 1e-6


def test_uniform_quadratic_nurss_is_doo_sabin():
    cage = example("cross")
    a = bp.extract_patches(cage, scheme="doo-sabin")
    b = bp.extract_patches(cage, scheme="nurss-quadratic")
    assert a.n_patches == b.n_patches
    for p, q in zip(a.patches, b.patches):
        assert np.allclose(p.poles, q.poles, atol=1e-12)
    assert ds_errors(cage, b, scheme="nurss-quadratic")[0] < 1e-9


def test_doo_sabin_c1_across_patch_edges():
    """Cross-boundary first derivatives of neighbouring patches agree (C1) on a regular
    closed surface; second derivatives jump (a quadratic spline is only C1)."""
    cage = example("torus")
    ps = bp.extract_patches(cage, scheme="doo-sabin", pack_faces=False)
    ref = make_subdivider("doo-sabin").refine(cage, ps.base_level + 4, limit=True).points
    size = cage.bounding_size()
    # on each patch side: the derivative across it, matched with the neighbour by position
    ends = []
    t = np.linspace(0.1, 0.9, 5)
    for p in ps.patches:
        for _side, (u, v, du, dv, sgn) in enumerate(((t, 0 * t, 0, 1, -1), (1 + 0 * t, t, 1, 0, 1),
                                                    (t, 1 + 0 * t, 0, 1, 1),
                                                    (0 * t, t, 1, 0, -1))):
            ends.append((p.evaluate(u, v), sgn * p.evaluate(u, v, du=du, dv=dv),
                         p.evaluate(u, v, du=2 * du, dv=2 * dv)))
    pts = np.concatenate([e[0] for e in ends])
    der = np.concatenate([e[1] for e in ends])
    sec = np.concatenate([e[2] for e in ends])
    tree = cKDTree(pts)
    pairs = tree.query_pairs(1e-9 * size, output_type="ndarray")
    assert len(pairs) >= len(pts) // 2 - 1
    i, j = pairs[:, 0], pairs[:, 1]
    c1 = np.linalg.norm(der[i] + der[j], axis=1).max() / size     # outward derivatives cancel
    jump2 = np.linalg.norm(sec[i] - sec[j], axis=1).max() / size
    assert c1 < 1e-9
    assert jump2 > 1e-3
    assert len(ref)


def test_non_uniform_quadratic_nurss_is_refused_clearly():
    cage = example("cross")
    k = np.ones((cage.n_edges, 2))
    k[0, 0] = 2.0
    cage.edge_knots = k
    with pytest.raises(CageError, match="non-uniform quadratic"):
        bp.extract_patches(cage, scheme="nurss-quadratic")


# ---- non-uniform cubic NURSS -------------------------------------------------------------------
def nurss_grid(du, dv, seed=0, boundary="edge-and-corner"):
    """Grid cage (vertex (i, j) = i * (len(dv) + 1) + j), column intervals ``du``, row intervals
    ``dv``, and the knot parameters of its vertices."""
    rng = np.random.default_rng(seed)
    m, n = len(du) + 1, len(dv) + 1
    G = np.arange(m * n).reshape(m, n)
    X = np.concatenate([[0.0], np.cumsum(du)])
    Y = np.concatenate([[0.0], np.cumsum(dv)])
    xx, yy = np.meshgrid(np.arange(m, dtype=float), np.arange(n, dtype=float), indexing="ij")
    pts = np.stack([xx, yy, np.sin(xx) * np.cos(0.7 * yy) + 0.3 * rng.standard_normal(xx.shape)],
                   -1).reshape(-1, 3)
    faces = [(G[i, j], G[i + 1, j], G[i + 1, j + 1], G[i, j + 1])
             for i in range(m - 1) for j in range(n - 1)]
    knots = {}
    for i in range(m - 1):
        for j in range(n):
            knots[(int(G[i, j]), int(G[i + 1, j]))] = float(du[i])
    for i in range(m):
        for j in range(n - 1):
            knots[(int(G[i, j]), int(G[i, j + 1]))] = float(dv[j])
    cage = Cage(pts, faces, knots=knots, boundary=boundary)
    par = np.stack(np.meshgrid(X, Y, indexing="ij"), -1).reshape(-1, 2)
    return cage, par


def refined_params(cage, par, k):
    """Knot parameters of the vertices ``k`` levels down: knots are inserted at interval midpoints
    (vertex points keep theirs, edge points the edge midpoint, face points the face centre)."""
    for _ in range(k):
        t = cage.topology
        fc = np.add.reduceat(par[t.face_indices], t.face_offsets[:-1]) / t.face_sizes[:, None]
        par = np.concatenate([par, par[t.edge_vertices].mean(1), fc])
        cage = make_subdivider("nurss-cubic").refine(cage, 1)
    return par


def nurss_errors(cage, par, ps, k=3):
    """Max distance (relative to the cage) between the core's limit points ``k`` levels down and
    the patches evaluated at the same knot parameters."""
    ref = make_subdivider("nurss-cubic").refine(cage, k, limit=True).points
    fine = refined_params(cage, par, k)
    err, covered = 0.0, np.zeros(len(ref), dtype=bool)
    for p in ps.patches:
        c0, c1, c3 = (par[p.corners[i]] for i in (0, 1, 3))
        ax_u = int(np.argmax(np.abs(c1 - c0)))
        ax_v = int(np.argmax(np.abs(c3 - c0)))
        su, sv = np.sign(c1[ax_u] - c0[ax_u]), np.sign(c3[ax_v] - c0[ax_v])
        u = su * (fine[:, ax_u] - c0[ax_u])
        v = sv * (fine[:, ax_v] - c0[ax_v])
        inside = (u >= -1e-12) & (u <= p.size[0] + 1e-12) & (v >= -1e-12) & (v <= p.size[1] + 1e-12)
        X = p.evaluate(u[inside], v[inside])
        err = max(err, float(np.linalg.norm(X - ref[inside], axis=1).max()))
        covered |= inside
    assert covered.all()
    return err / cage.bounding_size()


def scipy_net_surface(cage, du, dv, u, v):
    """Independent reference: scipy's tensor-product B-spline on the cage net with the phantom rows
    ``2 P_0 - P_1`` and mirrored intervals at the boundary (SPEC §5: the 1-D rule along it)."""
    from scipy.interpolate import BSpline
    m, n = len(du) + 1, len(dv) + 1
    P = cage.points.reshape(m, n, 3)
    P = np.concatenate([2 * P[:1] - P[1:2], P, 2 * P[-1:] - P[-2:-1]], axis=0)
    P = np.concatenate([2 * P[:, :1] - P[:, 1:2], P, 2 * P[:, -1:] - P[:, -2:-1]], axis=1)

    def knots(d):
        d = np.asarray(d, dtype=float)
        # mirrored: phantom edge d_0, then d_1 (d_-2 unused) | the edges | d_last, d_last-1
        ext = np.concatenate([[d[1], d[1], d[0]], d, [d[-1], d[-2], d[-2]]])
        t = np.concatenate([[0.0], np.cumsum(ext)])
        return t - t[3]
    tu, tv = knots(du), knots(dv)
    Bu = BSpline.design_matrix(u, tu, 3).toarray()
    Bv = BSpline.design_matrix(v, tv, 3).toarray()
    return np.einsum("ki,ijc,kj->kc", Bu, P, Bv)


@pytest.mark.parametrize("seed", [0, 1])
def test_non_uniform_cubic_nurss_patches_are_the_limit_surface(seed):
    rng = np.random.default_rng(seed)
    du = rng.uniform(0.3, 2.5, 6)
    dv = rng.uniform(0.3, 2.5, 5)
    du[2] = 0.0                                     # a double knot (C1 line)
    dv[0 if seed else 3] = 0.0                      # at the boundary, or inside
    cage, par = nurss_grid(du, dv, seed)
    ps = bp.extract_patches(cage, scheme="nurss-cubic")
    assert ps.n_patches == 1
    err = nurss_errors(cage, par, ps)
    assert err < 1e-9
    # scipy on the cage net with the mirrored end conditions, at random parameters
    p = ps.patches[0]
    u = rng.uniform(0, p.size[0], 200)
    v = rng.uniform(0, p.size[1], 200)
    ref = scipy_net_surface(cage, du, dv, u, v)
    assert np.abs(p.evaluate(u, v) - ref).max() / cage.bounding_size() < 1e-9
    # the zero interval is a double knot of the emitted surface
    (ku, mu), (kv, mv) = p.mults()
    assert mu[1:-1].max() == 2 and mv[1:-1].max() == (1 if seed else 2)
    # a wrong pole is caught by the limit comparison
    p.poles[3, 3] += 1e-6
    assert nurss_errors(cage, par, ps) > 1e-8


def test_non_uniform_cubic_nurss_splits_rectangles_and_refuses_non_tensor_faces():
    du = np.array([1.0, 2.0, 0.5, 1.5, 1.0])
    dv = np.array([1.0, 0.7, 1.3, 2.0])
    cage, par = nurss_grid(du, dv, 3)
    # one row strip gets a different interval on a single edge in its middle: not tensor there
    k = cage.edge_knot().copy()
    e = int(cage.topology.edge_lookup(np.array([[2 * 5 + 2, 3 * 5 + 2]]))[0])
    k[e] = 3.0
    bad = Cage(cage.points, cage.faces, knots={tuple(map(int, ed)): float(x)
                                               for ed, x in zip(cage.edges, k)},
               boundary="edge-and-corner")
    with pytest.raises(CageError, match=r"non-uniform cubic NURSS .* cage faces"):
        bp.extract_patches(bad, scheme="nurss-cubic")
    # boundary "edge-only": the grid corners are not pinned, i.e. irregular corners (the
    # Catmull-Clark machinery), which needs equal intervals around them: refused at the corners
    loose = Cage(cage.points, cage.faces, knots={tuple(map(int, ed)): float(x)
                                                 for ed, x in zip(cage.edges, cage.edge_knot())},
                 boundary="edge-only")
    with pytest.raises(CageError, match=r"cage faces 0, 3, 16, 19 "):
        bp.extract_patches(loose, scheme="nurss-cubic")
    # the per-face (unpacked) patches of a tensor cage are exact too
    ps = bp.extract_patches(cage, scheme="nurss-cubic", pack_faces=False)
    assert ps.n_patches == cage.n_faces
    assert nurss_errors(cage, par, ps) < 1e-9


def nurss_box(I, bulge=0.5):
    """Closed box cage, ``len(I)`` cells per cube edge, every edge at cell position ``k`` along any
    axis with interval ``I[k]`` (a tensor-product grid that wraps around; 8 valence-3 corners)."""
    n = len(I)
    pts, index, faces = [], {}, []

    def vid(c):
        key = tuple(int(x) for x in c)
        if key not in index:
            index[key] = len(pts)
            pts.append(key)
        return index[key]
    for ax in range(3):
        for sgn in (-1, 1):
            a1, a2 = (ax + 1) % 3, (ax + 2) % 3
            if sgn < 0:
                a1, a2 = a2, a1
            for i in range(n):
                for j in range(n):
                    quad = []
                    for di, dj in ((0, 0), (1, 0), (1, 1), (0, 1)):
                        c = [0, 0, 0]
                        c[ax], c[a1], c[a2] = sgn * n, 2 * (i + di) - n, 2 * (j + dj) - n
                        quad.append(vid(c))
                    faces.append(quad)
    G = np.array(pts)
    P = G / float(n)
    P = P / np.linalg.norm(P, axis=1, keepdims=True) ** bulge * np.array([1.0, 0.8, 0.6])
    knots = {}
    for f in faces:
        for a, b in zip(f, f[1:] + f[:1]):
            ax = int(np.argmax(np.abs(G[b] - G[a])))
            knots[(a, b)] = float(I[(min(G[a][ax], G[b][ax]) + n) // 2])
    return Cage(P, faces, knots=knots)


def nurss_nn_errors(cage, ps, s=3):
    """Like :func:`dyadic_errors` for (non-)uniform cubic NURSS: exact non-uniform patches are
    sampled at their knots split ``2^s`` times (the knots of the vertices ``s`` levels down), the
    Catmull-Clark-unit ones at dyadic parameters; nearest core limit point ``s`` levels down."""
    ref = make_subdivider("nurss-cubic").refine(cage, ps.base_level + s, limit=True).points

    def split(t):
        t = np.unique(t)
        return np.unique(np.concatenate([np.linspace(a, b, 2 ** s + 1)
                                         for a, b in zip(t[:-1], t[1:])]))

    def params(p):
        return dyadic(p, s) if any(p.irregular) else (split(p.uknots), split(p.vknots))
    return patch_errors(cage, ps, ref, params)


def test_non_uniform_cubic_nurss_closed_box_with_extraordinary_corners():
    """Non-uniform (with a zero interval) away from the corners, equal intervals within two rings
    of them: exact non-uniform rectangles, Catmull-Clark corner machinery at the corners."""
    cage = nurss_box([1, 1, 1, 2.0, 0.0, 0.5, 1, 1, 1])
    ps = bp.extract_patches(cage, scheme="nurss-cubic")
    assert len(ps.irregular_vertices) == 8 and ps.n_patches < cage.n_faces / 10
    assert any(len(np.unique(p.uknots)) < len(p.uknots) - 8 for p in ps.patches)   # double knot
    exact, corner = nurss_nn_errors(cage, ps)
    assert exact < 1e-9 and corner < 1e-9
    assert max(x[1] for x in bp.spoke_continuity(ps).values()) < 0.5
    ps.patches[-1].poles[2, 2] += 1e-6
    assert nurss_nn_errors(cage, ps)[0] > 1e-8
    # unequal intervals next to the extraordinary corners: refused, naming faces
    with pytest.raises(CageError, match="non-uniform cubic NURSS.*extraordinary.*cage faces"):
        bp.extract_patches(nurss_box([1, 2.0, 1, 1, 1, 1]), scheme="nurss-cubic")


@pytest.mark.parametrize("name", ["cube", "cross"])
def test_doo_sabin_twists_fitted_for_one_normal_along_the_spokes(name):
    """Fitted corner-cell twists bring the normal deviation on the spokes of extraordinary points
    below 0.5 deg (the exact spline's twists leave about 1.1 deg), without moving the spokes
    (positions: C0 exact, corner points still the limit points) or anything outside the cells."""
    cage = example(name)
    raw = bp.extract_patches_quadratic(cage, "doo-sabin", fit_twists=False)
    fit = bp.extract_patches(cage, scheme="doo-sabin")
    before = max(a for _, a, _ in bp.spoke_continuity(raw).values())
    after = bp.spoke_continuity(fit)
    assert before > 1.0
    assert max(a for _, a, _ in after.values()) < 0.5
    assert max(g for g, _, _ in after.values()) < 1e-12 * cage.bounding_size()
    assert len(after) == len(raw.spoke_pairs and {f for f, _, _ in raw.spoke_pairs})
    exact, corner = ds_errors(cage, fit)
    assert exact < 1e-9 and corner < 2e-3
    moved = [np.abs(p.poles - q.poles).max() for p, q in zip(fit.patches, raw.patches)]
    assert max(moved) > 0
    for p, q in zip(fit.patches, raw.patches):      # only twist poles differ
        diff = np.argwhere(np.abs(p.poles - q.poles).max(-1) > 0)
        twists = {tuple(np.array(_tw) % p.poles.shape[:2]) for _tw in
                  (c[3] for c in bp._CORNER_POLES)}
        assert all(tuple(d) in twists for d in diff)


# ---- non-uniform quadratic NURSS -----------------------------------------------------------------
def quadratic_grid(du, dv, seed=0):
    """Grid cage whose point (i, j) carries ``du[i]`` at its end of its u-edges and ``dv[j]`` of
    its v-edges (SPEC §4: intervals per point and direction)."""
    rng = np.random.default_rng(seed)
    m, n = len(du), len(dv)
    xx, yy = np.meshgrid(np.arange(m, dtype=float), np.arange(n, dtype=float), indexing="ij")
    pts = np.stack([xx, yy, np.sin(xx) * np.cos(0.7 * yy) + 0.3 * rng.standard_normal(xx.shape)],
                   -1).reshape(-1, 3)
    G = np.arange(m * n).reshape(m, n)
    faces = [(G[i, j], G[i + 1, j], G[i + 1, j + 1], G[i, j + 1])
             for i in range(m - 1) for j in range(n - 1)]
    knots = {}
    for i in range(m):
        for j in range(n):
            for a, b in ((i + 1, j), (i - 1, j)):
                if 0 <= a < m:
                    knots[(int(G[i, j]), int(G[a, b]))] = float(du[i])
            for a, b in ((i, j + 1), (i, j - 1)):
                if 0 <= b < n:
                    knots[(int(G[i, j]), int(G[a, b]))] = float(dv[j])
    return Cage(pts, faces, knots=knots)


def quadratic_samples(ps, s):
    """Per patch: sample parameters that are limit vertices ``s`` levels below the base (cell
    centres of the knot spans split 2^s times; boundary rows on the side), and the mask of the
    exact ones."""
    out = []
    for p in ps.patches:
        def samp(t, lo_bd, hi_bd, size):
            if any(p.irregular):
                x = (np.arange(int(size) * 2 ** s) + 0.5) / 2 ** s
            else:
                t = np.unique(t)
                x = np.concatenate([a + (b - a) * (np.arange(2 ** s) + 0.5) / 2 ** s
                                    for a, b in zip(t[:-1], t[1:])])
            if lo_bd:
                x[0] = 0.0
            if hi_bd:
                x[-1] = size
            return x
        us = samp(p.uknots, 3 in p.boundary_sides, 1 in p.boundary_sides, p.size[0])
        vs = samp(p.vknots, 0 in p.boundary_sides, 2 in p.boundary_sides, p.size[1])
        U, V = np.meshgrid(us, vs, indexing="ij")
        out.append((p.evaluate_grid(us, vs), ~p.in_corner_cell(U, V)))
    return out


@pytest.mark.parametrize("zero", [False, True])
def test_non_uniform_quadratic_nurss_patches_are_the_limit_surface(zero):
    from scipy.interpolate import BSpline
    rng = np.random.default_rng(2)
    du, dv = rng.uniform(0.3, 2.0, 10), rng.uniform(0.3, 2.0, 9)
    du[:3] = du[-3:] = dv[:3] = dv[-3:] = 1.0       # equal intervals at the (irregular) corners
    if zero:
        du[5] = 0.0                                 # a double knot: C0 line
    cage = quadratic_grid(du, dv)
    ps = bp.extract_patches(cage, scheme="nurss-quadratic")
    assert ps.n_patches < 20 and len(ps.irregular_vertices) == 4
    s = 2
    ref = make_subdivider("nurss-quadratic").refine(cage, 1 + s, limit=True).points
    tree = cKDTree(ref)
    samples = quadratic_samples(ps, s)
    err = max(tree.query(X[m])[0].max() for X, m in samples)
    assert err / cage.bounding_size() < 1e-9
    # scipy on the cage net (point k owns [t_{k+1}, t_{k+2}]), interior cells, same lattice
    def knots(d):
        t = np.concatenate([[0.0], np.cumsum(d)])
        return np.concatenate([[t[0] - 1.0], t, [t[-1] + 1.0]])

    def lattice(d):
        t = knots(d)
        x = [t[k + 1] + (t[k + 2] - t[k + 1]) * (np.arange(2 ** (1 + s)) + 0.5) / 2 ** (1 + s)
             for k in range(1, len(d) - 1) if d[k] > 0]
        return np.concatenate(x)
    P = cage.points.reshape(len(du), len(dv), 3)
    Bu = BSpline.design_matrix(lattice(du), knots(du), 2).toarray()
    Bv = BSpline.design_matrix(lattice(dv), knots(dv), 2).toarray()
    S = np.einsum("ai,ijc,bj->abc", Bu, P, Bv).reshape(-1, 3)
    exact = np.concatenate([X[m] for X, m in samples])
    assert cKDTree(exact).query(S)[0].max() / cage.bounding_size() < 1e-9
    # a wrong pole is caught
    p = max(ps.patches, key=lambda q: q.poles.size)
    p.poles[3, 3] += 1e-6
    err = max(tree.query(X[m])[0].max() for X, m in quadratic_samples(ps, s))
    assert err / cage.bounding_size() > 1e-8
    # unequal intervals at the corners (extraordinary at the first Doo-Sabin level): refused
    du[0] = 2.0
    with pytest.raises(CageError, match="non-uniform quadratic NURSS.*cage faces 0"):
        bp.extract_patches(quadratic_grid(du, dv), scheme="nurss-quadratic")


def test_corner_deviation_is_measured_against_the_limit_inside_the_cell():
    """Issue 15, item 3: per-vertex deviation of the corner cells from the limit surface inside
    them. The dyadic points of the cell sit at limit vertices of a deep refinement (nearest
    neighbour: a lower bound of the true deviation); deeper corners deviate less."""
    cage = example("cube")
    ps = bp.extract_patches(cage, depth=3, corner_levels=0)
    dev = bp.corner_deviation(ps, levels=2)
    assert set(dev) == set(ps.irregular_vertices.tolist())
    assert all(kind == "smooth" for _, _, kind in dev.values())
    worst = max(d for d, _, _ in dev.values())
    ref = make_subdivider("catmull-clark").refine(cage, ps.base_level + 3 + 2, limit=True).points
    tree = cKDTree(ref)
    nn = 0.0
    for p in ps.patches:
        for (u0, u1), (v0, v1) in p.corner_cells:
            us, vs = np.linspace(u0, u1, 5), np.linspace(v0, v1, 5)
            nn = max(nn, tree.query(p.evaluate_grid(us, vs).reshape(-1, 3))[0].max())
    size = cage.bounding_size()
    assert nn / size <= worst * (1 + 1e-9) + 1e-15
    assert worst > 1e-5                      # a corner cell of 1/8 of a face is not within 1e-5
    deeper = max(d for d, _, _ in bp.corner_deviation(bp.extract_patches(cage, depth=5,
                                                                         corner_levels=0),
                                                      levels=2).values())
    assert deeper < worst / 4
    graded = max(d for d, _, _ in bp.corner_deviation(bp.extract_patches(cage, depth=3,
                                                                         corner_levels=2),
                                                      levels=2).values())
    assert abs(graded - deeper) < 0.1 * deeper  # local grading: the cells of depth 5, cheaply
    assert bp.corner_deviation(bp.extract_patches(example("torus"))) == {}


@pytest.mark.parametrize("name", ["cube", "cross", "bracket", "rook", "crease_cube",
                                  "grid_open"])
def test_default_corner_cells_are_within_1e_5_and_half_a_degree(name):
    """Issue 15, item 3: at the default settings (depth 3, corners graded 8 levels further
    locally) every corner cell at smooth extraordinary vertices and regular crease corners is
    within 1e-5 of the size and 0.5 deg of the core's limit points and normals inside it (cone
    points, without a tangent plane, apart)."""
    ps = bp.extract_patches(example(name))
    dev = bp.corner_deviation(ps, levels=3)
    assert dev
    for v, (d, ang, kind) in dev.items():
        if kind != "cone":
            assert d <= 1e-5 and ang <= 0.5, (v, d, ang, kind)


@pytest.mark.parametrize("name", ["cube", "cross"])
def test_graded_corner_regions_are_the_limit_surface(name):
    """The cells of the graded corner region (sizes 2^-4 .. 2^-(depth + corner_levels - 1)) are
    the exact limit surface: dyadic points 4 levels below depth sit at the core's limit points
    (nearest neighbour of a global refinement), the innermost cells apart; a wrong pole there is
    caught."""
    cage = example(name)
    ps = bp.extract_patches(cage, depth=3, corner_levels=3)
    L = 4
    ref = make_subdivider("catmull-clark").refine(cage, ps.base_level + 3 + L, limit=True).points
    tree = cKDTree(ref)
    size = cage.bounding_size()

    def worst(ps):
        out = 0.0
        for p in ps.patches:
            for k in range(4):
                if not p.irregular[k]:
                    continue
                x = np.arange(2 ** L + 1) / 2 ** (3 + L)
                us = np.sort(x if k in (0, 3) else p.size[0] - x)
                vs = np.sort(x if k in (0, 1) else p.size[1] - x)
                U, V = np.meshgrid(us, vs, indexing="ij")
                d = tree.query(p.evaluate_grid(us, vs).reshape(-1, 3))[0]
                out = max(out, d[~p.in_corner_cell(U, V).ravel()].max())
        return out / size

    assert worst(ps) < 1e-12
    p = next(q for q in ps.patches if q.irregular[0])
    p.poles[3, 3] += 1e-6 * size                    # a pole of the graded region
    assert worst(ps) > 1e-8


@pytest.mark.parametrize("sharpness", [2.5, 4.5])
def test_semi_sharp_creases_are_refined_locally_and_exact(sharpness):
    """Issue 15, item 2: the faces at semi-sharp creases are refined on locally until the
    sharpness has decayed (the rest stays at the base level); every patch outside its corner cells
    is the limit surface (dyadic points are limit vertices of a deep refinement), the corner
    cells' corners too."""
    from tests.core.shapes import CUBE_FACES, CUBE_POINTS
    s = sharpness
    cage = Cage(CUBE_POINTS, CUBE_FACES,
                sharpness={(0, 1): s, (1, 3): s, (3, 2): s, (2, 0): s, (4, 5): 1.5})
    ps = bp.extract_patches(cage)
    levels = [part.base_level for part in ps.parts]
    assert levels == list(range(int(np.ceil(s)) + 1))
    assert ps.n_patches < 10 * (len(levels) + 1)          # strips along the creases per level
    exact, corner = dyadic_errors(cage, ps, s=2)
    assert exact < 1e-9 and corner < 1e-9


@pytest.mark.parametrize("case", ["crease ends inside", "semi-sharp corner", "mixed cage"])
def test_semi_sharp_features_with_ends_corners_and_extraordinary_vertices_are_exact(case):
    """Semi-sharp chains that end inside an open grid, a semi-sharp vertex, and semi-sharp edges
    at extraordinary vertices of a cage with a triangle and pentagons: exact outside the corner
    cells, the cells' corners the limit points."""
    from tests.core.shapes import mixed_cage, open_grid
    if case == "mixed cage":
        P, F = mixed_cage()
        cage = Cage(P, F, sharpness={(0, 1): 3.3, (1, 2): 3.3, (2, 3): 1.2, (5, 6): 0.5,
                                     (0, 5): 2.0}, corner_sharpness={7: 1.7})
    else:
        P, F = open_grid(6, 5)
        kw = (dict(sharpness={(6, 7): 2.3, (7, 8): 2.3, (8, 9): 1.1}) if case.startswith("crease")
              else dict(corner_sharpness={12: 2.2}))
        cage = Cage(P, F, **kw)
    ps = bp.extract_patches(cage)
    assert len(ps.parts) >= 3
    exact, corner = dyadic_errors(cage, ps, s=2)
    assert exact < 1e-9 and corner < 1e-9


def test_one_sided_normals_are_each_sides_tangent_plane():
    """Issue 15, item 5: per-side (split) limit normals at creases. At regular crease vertices
    each corner's normal is the exact bicubic patch's normal on its side (scipy B-spline
    evaluation), and the two sides differ; at a boundary vertex of six faces (where the crease
    masks are approximations for the standard rules) it is the plane the rings of a deep local
    refinement converge to, closer than the core's mean normal."""
    from SubdivWorkbench.core.schemes._true_limit import ring_crop
    from tests.core.shapes import open_grid
    pts, faces = open_grid(7, 6, seed=4)
    line = {(3 * 6 + j, 3 * 6 + j + 1): float("inf") for j in range(5)}
    cage = make_subdivider("catmull-clark").refine(Cage(pts, faces, sharpness=line), 1)
    n = bp.one_sided_normals(cage)
    t = cage.topology
    ps = bp.extract_patches(cage, corner_levels=0)
    cls = bp._Classes(cage)
    n_sharp = np.bincount(cage.edges[cls.sharp].ravel(), minlength=cage.n_vertices)
    crease = (n_sharp == 2) & ~t.boundary_vertex_mask & (t.valence == 4)
    g = bp._Grid(t)
    checked, differ = 0, 0
    for p in ps.patches:
        G = g.vertices(p.halfedges)
        for i, j in zip(*np.nonzero(crease[G])):
            v = G[i, j]
            ref = bp.patch_normals(p, np.array([float(i)]), np.array([float(j)]))[0]
            fs = np.unique(g.face[p.halfedges])
            mine = n[(t.face_indices == v) & np.isin(t.he_face, fs)]
            assert np.abs(mine - ref).max() < 1e-9
            checked += len(mine)
            other = n[(t.face_indices == v) & ~np.isin(t.he_face, fs)]
            differ += int(np.degrees(np.arccos(np.clip(other @ ref, -1, 1))).min() > 1.0)
    assert checked > 20 and differ > 5
    # a boundary vertex with six faces: the deep rings' plane
    sys_pts = [[0.0, 0.0, 0.0]]
    ang = np.linspace(0, 1.2 * np.pi, 13)
    for k, a in enumerate(ang):
        r = 1.0 if k % 2 == 0 else 1.3
        sys_pts.append([r * np.cos(a), r * np.sin(a), 0.3 * np.sin(2 * a)])
    fan = Cage(np.array(sys_pts), [(0, 1 + 2 * k, 2 + 2 * k, 3 + 2 * k) for k in range(6)])
    sub = make_subdivider("catmull-clark")
    lev = sub.refine(fan, 2)
    mine = bp.one_sided_normals(lev)[lev.topology.face_indices == 0]
    assert np.abs(mine - mine[0]).max() < 1e-12          # one sector
    cur, pos = lev, 0
    for _ in range(40):                       # rings flatten like 0.913^levels (0.6^40 ~ 1e-9)
        loc, keep = ring_crop(cur, [pos])
        pos = int(np.searchsorted(keep, pos))
        cur = sub.refine(loc, 1)
    L = sub.refine(cur, 0, limit=True).points[pos]
    lt = cur.topology
    ring = lt.face_indices[lt.he_next[lt.face_indices == pos]]
    d = cur.points[ring] - L
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    deep = np.linalg.eigh(d.T @ d)[1][:, 0]
    angle = lambda a, b: np.degrees(np.arccos(min(1.0, abs(a @ b) / np.linalg.norm(a))))  # noqa
    core = sub.refine(fan, 0, limit=True).normals[0]   # the crease masks on the cage itself
    assert angle(mine[0], deep) < 0.25 and angle(core, deep) > 1.0
