"""Catmull-Clark and Doo-Sabin on a regular grid are uniform bicubic / biquadratic B-spline
refinement (SPEC §2, §3), checked against scipy's B-spline evaluation."""

import numpy as np
import pytest

from SubdivWorkbench.core import Cage, make_subdivider

from .refs import (boundary_loop, grid_cage_arrays, periodic_cubic, periodic_quadratic,
                   tensor_eval)

M = 11


@pytest.fixture(scope="module")
def grid():
    pts, faces, index = grid_cage_arrays(M, M)
    return pts, faces, index


def params_after(scheme, faces, levels, degree):
    """Parameter of every refined vertex: the scheme applied to the planar grid (i, j, 0).

    B-splines have linear precision, so in the interior these must form the lattice of spacing
    2^-levels (offset by the Greville abscissae); the test checks that before using them."""
    i, j = np.meshgrid(np.arange(M, dtype=float), np.arange(M, dtype=float), indexing="ij")
    flat = np.stack([i, j, 0 * i], -1).reshape(-1, 3)
    return make_subdivider(scheme).refine(Cage(flat, faces), levels).points[:, :2]


@pytest.mark.parametrize("scheme, degree", [("catmull-clark", 3), ("doo-sabin", 2)])
@pytest.mark.parametrize("levels", [1, 2, 3])
def test_refined_net_is_the_same_tensor_product_bspline(grid, scheme, degree, levels):
    """Catmull-Clark: bicubic, Doo-Sabin: biquadratic. Control point i of the cage sits at its
    Greville abscissa i, so the knots are at ``i - (degree + 1) / 2``; the refined net is the
    same spline with knot spacing ``h = 2^-levels``."""
    pts, faces, _ = grid
    out = make_subdivider(scheme).refine(Cage(pts, faces), levels)
    uv = params_after(scheme, faces, levels, degree)
    h = 2.0 ** -levels
    inside = (uv >= 1.0 - 1e-9).all(1) & (uv <= M - 2.0 + 1e-9).all(1)
    first = uv[inside].min(0)                    # centre of the first refined control point
    lat = (uv[inside] - first) / h
    assert np.allclose(lat, np.round(lat), atol=1e-9), "parameters are not a lattice"
    ku = np.round(lat).astype(int)
    shape = ku.max(0) + 1
    net = np.full((shape[0], shape[1], 3), np.nan)
    net[ku[:, 0], ku[:, 1]] = out.points[inside]
    assert not np.isnan(net).any()
    rng = np.random.default_rng(7)
    lo, hi = (degree + 1) / 2 + 0.5, M - (degree + 1) / 2 - 1.5
    u, v = rng.uniform(lo, hi, 400), rng.uniform(lo, hi, 400)
    half = (degree + 1) / 2
    ref = tensor_eval(pts.reshape(M, M, 3), degree, u, v, offset=-half)
    got = tensor_eval(net, degree, u - first[0], v - first[1], spacing=h, offset=-half * h)
    assert np.abs(got - ref).max() < 1e-12


def test_catmull_clark_limit_points_on_the_bicubic(grid):
    pts, faces, _ = grid
    cage = Cage(pts, faces)
    for levels in (0, 1, 2):
        out = make_subdivider("catmull-clark").refine(cage, levels, limit=True)
        uv = params_after("catmull-clark", faces, levels, 3)
        inside = (uv >= 3.0).all(1) & (uv <= M - 4.0).all(1)
        ref = tensor_eval(pts.reshape(M, M, 3), 3, uv[inside, 0], uv[inside, 1], offset=-2.0)
        assert np.abs(out.points[inside] - ref).max() < 1e-12
        # normals: the cross product of the B-spline's partial derivatives
        n = _bspline_normals(pts.reshape(M, M, 3), 3, uv[inside], offset=-2.0)
        assert np.abs(np.einsum("ij,ij->i", out.normals[inside], n)).min() > 1 - 1e-10


def _bspline_normals(net, degree, uv, offset):
    from scipy.interpolate import BSpline
    m, n = net.shape[:2]
    tu = offset + np.arange(m + degree + 1, dtype=float)
    tv = offset + np.arange(n + degree + 1, dtype=float)
    out = []
    for d in ((1, 0), (0, 1)):
        cols = []
        for c in range(3):
            # derivative along u: differentiate the u-spline of each column
            su = BSpline(tu, net[:, :, c], degree)
            Bu = su.derivative(d[0])(uv[:, 0]) if d[0] else su(uv[:, 0])      # (p, n)
            sv = BSpline(tv, np.eye(n), degree)
            Bv = sv.derivative(d[1])(uv[:, 1]) if d[1] else sv(uv[:, 1])      # (p, n)
            cols.append(np.einsum("pj,pj->p", Bu, Bv))
        out.append(np.stack(cols, -1))
    nrm = np.cross(out[0], out[1])
    return nrm / np.linalg.norm(nrm, axis=1, keepdims=True)


def test_doo_sabin_limit_points_on_the_biquadratic(grid):
    pts, faces, _ = grid
    for levels in (0, 1, 2):
        out = make_subdivider("doo-sabin").refine(Cage(pts, faces), levels, limit=True)
        uv = params_after("doo-sabin", faces, levels, 2)
        inside = (uv >= 2.0).all(1) & (uv <= M - 3.0).all(1)
        ref = tensor_eval(pts.reshape(M, M, 3), 2, uv[inside, 0], uv[inside, 1], offset=-1.5)
        assert np.abs(out.points[inside] - ref).max() < 1e-12
        n = _bspline_normals(pts.reshape(M, M, 3), 2, uv[inside], offset=-1.5)
        assert np.abs(np.einsum("ij,ij->i", out.normals[inside], n)).min() > 1 - 1e-10


def test_catmull_clark_boundary_is_the_cubic_bspline_of_the_boundary_polygon(grid):
    pts, faces, index = grid
    cage = Cage(pts, faces)
    loop0 = boundary_loop(cage.face_offsets, cage.face_indices, index(0, 0))
    levels = 3
    out = make_subdivider("catmull-clark").refine(cage, levels, limit=True)
    loop = boundary_loop(out.face_offsets, out.face_indices, index(0, 0))
    assert len(loop) == len(loop0) * 2 ** levels
    u = np.arange(len(loop)) / 2.0 ** levels
    ref = periodic_cubic(pts[loop0], u)
    assert np.abs(out.points[loop] - ref).max() < 1e-12
    # and the refined boundary polygon itself describes the same curve
    ctrl = make_subdivider("catmull-clark").refine(cage, levels)
    rng = np.random.default_rng(5)
    s = rng.uniform(0, len(loop0), 300)
    got = periodic_cubic(ctrl.points[loop], s * 2 ** levels)
    assert np.abs(got - periodic_cubic(pts[loop0], s)).max() < 1e-12


def test_doo_sabin_boundary_is_the_chaikin_curve_of_the_boundary_polygon(grid):
    pts, faces, index = grid
    cage = Cage(pts, faces)
    loop0 = boundary_loop(cage.face_offsets, cage.face_indices, index(0, 0))
    N = len(loop0)
    rng = np.random.default_rng(9)
    s = rng.uniform(0, N, 300)
    ref = periodic_quadratic(pts[loop0], s)
    for levels in (1, 2, 3):
        out = make_subdivider("doo-sabin").refine(cage, levels)
        loop = boundary_loop(out.face_offsets, out.face_indices, int(out.boundary_edges[0, 0]))
        assert len(loop) == N * 2 ** levels
        h = 2.0 ** -levels
        # the loop is the Chaikin refinement: its points are centred at (r + 1/2) h - 1/2, up to
        # where the walk started
        errors = [np.abs(periodic_quadratic(np.roll(out.points[loop], -shift, axis=0), s,
                                            spacing=h, first=0.5 * h - 0.5) - ref).max()
                  for shift in range(len(loop))]
        assert min(errors) < 1e-12


def test_infinitely_sharp_crease_is_the_cubic_bspline_of_the_crease_polygon(grid):
    pts, faces, index = grid
    row = M // 2
    crease = {(index(i, row), index(i + 1, row)): float("inf") for i in range(M - 1)}
    cage = Cage(pts, faces, sharpness=crease)
    levels = 3
    out = make_subdivider("catmull-clark").refine(cage, levels, limit=True)
    ctrl = make_subdivider("catmull-clark").refine(cage, levels)
    # the crease polygon after refinement: walk the sharp edges from the first vertex
    sharp = {k for k, s in ctrl.sharpness.items() if s == float("inf")}
    adj = {}
    for a, b in sharp:
        adj.setdefault(a, []).append(b)
        adj.setdefault(b, []).append(a)
    seq = [index(0, row)]
    prev = None
    while True:
        nxt = [x for x in adj[seq[-1]] if x != prev]
        if not nxt:
            break
        prev = seq[-1]
        seq.append(nxt[0])
    assert len(seq) == (M - 1) * 2 ** levels + 1
    poly = pts[[index(i, row) for i in range(M)]]
    h = 2.0 ** -levels
    # away from the pinned ends the crease is the uniform cubic B-spline of its polygon
    from scipy.interpolate import BSpline
    spline = BSpline(np.arange(M + 4, dtype=float) - 2.0, poly, 3)
    u = np.arange(len(seq)) * h
    mid = (u >= 3) & (u <= M - 4)
    assert np.abs(out.points[np.array(seq)[mid]] - spline(u[mid])).max() < 1e-12
    # the refined crease polygon is the same cubic with spacing h
    fine = BSpline(np.arange(len(seq) + 4, dtype=float) * h - 2 * h, ctrl.points[seq], 3)
    s = np.linspace(3, M - 4, 200)
    assert np.abs(fine(s) - spline(s)).max() < 1e-12
