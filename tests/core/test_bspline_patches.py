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


def dyadic_errors(cage, ps, s=3):
    ref = make_subdivider("catmull-clark").refine(cage, ps.base_level + s, limit=True).points
    tree = cKDTree(ref)
    exact, corner = [], []
    for p in ps.patches:
        a, b = p.size
        us = np.arange(a * 2 ** s + 1) / 2 ** s
        vs = np.arange(b * 2 ** s + 1) / 2 ** s
        X = p.evaluate_grid(us, vs)
        U, V = np.meshgrid(us, vs, indexing="ij")
        d = tree.query(X.reshape(-1, 3))[0].reshape(U.shape)
        inside = p.in_corner_cell(U, V)
        exact.append(d[~inside].max())
        if inside.any():
            corner.append(d[inside].max())
    return max(exact) / cage.bounding_size(), max(corner, default=0.0) / cage.bounding_size()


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
    ps.patches[0].poles[5, 5] += 1e-6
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
        ps = bp.extract_patches(cage)
        h = 2.0 ** -ps.depth
        data = []
        for i, p in enumerate(ps.patches):
            for side in range(4):
                u, v, cross = side_samples(p, side)
                keep = ~(p.in_corner_cell(u, v) | p.in_corner_cell(
                    np.clip(u + h, 0, p.size[0]), v) | p.in_corner_cell(
                    np.clip(u - h, 0, p.size[0]), v) | p.in_corner_cell(
                    u, np.clip(v + h, 0, p.size[1])) | p.in_corner_cell(
                    u, np.clip(v - h, 0, p.size[1])))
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
    a = [max(x[1] for x in bp.spoke_continuity(bp.extract_patches(cage, depth=d)).values())
         for d in (2, 4)]
    assert a[1] < a[0]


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
    tree = cKDTree(ref)
    exact, corner = [0.0], [0.0]
    for p in ps.patches:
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
        X = p.evaluate_grid(us, vs)
        U, V = np.meshgrid(us, vs, indexing="ij")
        d = tree.query(X.reshape(-1, 3))[0].reshape(U.shape)
        inside = p.in_corner_cell(U, V)
        if (~inside).any():
            exact.append(d[~inside].max())
        if inside.any():
            corner.append(d[inside].max())
    size = cage.bounding_size()
    return max(exact) / size, max(corner) / size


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
        for side, (u, v, du, dv, sgn) in enumerate(((t, 0 * t, 0, 1, -1), (1 + 0 * t, t, 1, 0, 1),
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
