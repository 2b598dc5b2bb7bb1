"""Subdivision curves (SPEC §1) against references written here: exact rational de Boor on knot
vectors built in the test from the documented parametrisation, the SPEC formulas in fractions,
scipy's BSpline, and the thesis' closed forms."""

from fractions import Fraction as Fr

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import BSpline

from SubdivWorkbench.core import CageError
from SubdivWorkbench.core import curves as C


# ---- references -----------------------------------------------------------------------------
def de_boor(t, c, p, x):
    """Exact de Boor (The NURBS Book A3.1) on the last nonempty span starting at or before x
    (right limits at knots, the left limit at the end); ``t``, ``c`` Fractions."""
    k = max(j for j in range(p, len(c)) if t[j] <= x and t[j] < t[j + 1])
    d = [list(c[j + k - p]) for j in range(p + 1)]
    for r in range(1, p + 1):
        for j in range(p, r - 1, -1):
            lo, hi = t[j + k - p], t[j + 1 + k - r]
            a = (x - lo) / (hi - lo)
            d[j] = [(1 - a) * u + a * v for u, v in zip(d[j - 1], d[j])]
    return d[p]


def reference_spline(points, degree, closed, intervals):
    """``(t, c, a, b)``: the curve as an unclamped B-spline, written from the module's contract:
    span ``[k_j, k_j+1]`` has length ``d_(j + l//2)``, point i weighs the basis function on
    ``[k_(i-l), k_(i+1)]``, parameter 0 at the site of P_0 (odd) / the knot between P_0 and P_1
    (even); open curves extended by point reflection through the end sites."""
    P = [[Fr(v) for v in p] for p in points]
    n, deg, m = len(P), degree, degree // 2
    if intervals is None:
        count = n if closed or degree % 2 == 0 else n - 1
        d = [Fr(1)] * count
    else:
        d = [Fr(v) for v in intervals]

    def dd(i):                                   # interval at extended index i
        if closed:
            return d[i % n]
        if deg % 2:                                # segment intervals, mirrored through the ends
            if i < 0:
                i = -i - 1
            elif i > n - 2:
                i = 2 * n - 3 - i
            return d[i]
        return d[i] if 0 <= i < n else Fr(1)

    def pt(i):                                   # extended point i
        if closed:
            return P[i % n]
        if 0 <= i < n:
            return P[i]
        if deg % 2:
            a, k = (0, -i) if i < 0 else (n - 1, i - n + 1)
            mirror = P[a - k] if a else P[k]
            return [2 * u - v for u, v in zip(P[a], mirror)]
        if i < 0:
            return [u + v - w for u, v, w in zip(P[0], P[1], P[1 - i])]
        return [u + v - w for u, v, w in zip(P[n - 2], P[n - 1], P[2 * n - 3 - i])]

    base = 0 if deg % 2 else 1

    def knot(j):                                 # k_j = sum of the intervals base .. j+m-1
        q = j + m
        if q >= base:
            return sum((dd(i) for i in range(base, q)), Fr(0))
        return -sum((dd(i) for i in range(q, base)), Fr(0))

    if closed:
        lo, hi = -deg - 1, n + deg + 1               # more than a period
        a, b = Fr(0), knot(n - m if deg % 2 else n + 1 - m)
    else:
        ph = m if deg % 2 else m - 1
        lo, hi = -ph, n + ph
        a, b = Fr(0), knot(n - 1 - m)
    c = [pt(i) for i in range(lo, hi)]
    t = [knot(j) for j in range(lo - deg, hi + 1)]
    return t, c, a, b


def rational_samples(a, b, count=23):
    return [a + (b - a) * Fr(i, count - 1) for i in range(count)]


def curve_values(points, degree, closed, intervals, xs):
    """The reference curve at the parameters ``xs`` (floats of the exact values)."""
    t, c, a, b = reference_spline(points, degree, closed, intervals)
    out = [de_boor(t, c, degree, a + (x - a) % (b - a) if closed else x) for x in xs]
    return np.array([[float(v) for v in p] for p in out])


def integer_polygon(n, dim=2, seed=0):
    return np.random.default_rng(seed).integers(-9, 10, size=(n, dim)).astype(float)


def dyadic_intervals(count, seed, zeros=()):
    rng = np.random.default_rng(seed)
    d = rng.integers(1, 9, size=count) / 4.0       # exact in binary, so halves stay exact
    d[list(zeros)] = 0.0
    return d


# ---- masks and explicit rules -------------------------------------------------------------------
def test_masks_are_the_binomial_coefficients():
    np.testing.assert_array_equal(C.mask(1), [0.5, 1, 0.5])
    np.testing.assert_array_equal(C.mask(2), np.array([1, 3, 3, 1]) / 4)
    np.testing.assert_array_equal(C.mask(3), np.array([1, 4, 6, 4, 1]) / 8)
    for degree in range(1, 8):
        s = C.mask(degree)
        assert s[0::2].sum() == pytest.approx(1) and s[1::2].sum() == pytest.approx(1)


def test_chaikin_and_cubic_rules_closed():
    P = integer_polygon(7, 3, seed=3)
    Q, d = C.refine(P, 2, 1, closed=True)
    assert d is None and len(Q) == 14
    nxt = np.roll(P, -1, axis=0)
    np.testing.assert_allclose(Q[0::2], 0.75 * P + 0.25 * nxt, atol=1e-14)
    np.testing.assert_allclose(Q[1::2], 0.25 * P + 0.75 * nxt, atol=1e-14)
    Q, _ = C.refine(P, 3, 1, closed=True)
    prv = np.roll(P, 1, axis=0)
    np.testing.assert_allclose(Q[0::2], (prv + 6 * P + nxt) / 8, atol=1e-14)
    np.testing.assert_allclose(Q[1::2], (P + nxt) / 2, atol=1e-14)


def test_open_ends():
    P = integer_polygon(6, 2, seed=4)
    Q, _ = C.refine(P, 3, 1)                      # Catmull-Clark crease-to-corner rule
    assert len(Q) == 11
    np.testing.assert_array_equal(Q[0], P[0])
    np.testing.assert_array_equal(Q[-1], P[-1])
    np.testing.assert_allclose(Q[1], (P[0] + P[1]) / 2, atol=1e-14)
    np.testing.assert_allclose(Q[2], (P[0] + 6 * P[1] + P[2]) / 8, atol=1e-14)
    Q, _ = C.refine(P, 2, 1)                      # plain Chaikin, no end rule
    assert len(Q) == 10
    np.testing.assert_allclose(Q[0], 0.75 * P[0] + 0.25 * P[1], atol=1e-14)
    np.testing.assert_allclose(Q[-1], 0.25 * P[-2] + 0.75 * P[-1], atol=1e-14)
    for degree in (1, 3, 5):
        Q, _ = C.refine(P, degree, 3)
        assert len(Q) == 8 * (len(P) - 1) + 1
        np.testing.assert_array_equal(Q[[0, -1]], P[[0, -1]])


# ---- the refined polygon is the same spline --------------------------------------------------
@pytest.mark.parametrize("closed", [False, True])
@pytest.mark.parametrize("degree", [1, 2, 3, 4, 5, 6])
def test_uniform_refinement_is_knot_insertion(degree, closed):
    P = integer_polygon(9, 2, seed=degree)
    levels = 2
    Q, d = C.refine(P, degree, levels, closed)
    assert d is None
    a, b = C.parameter_range(len(P), degree, closed)
    xs = rational_samples(Fr(a), Fr(b))
    before = curve_values(P, degree, closed, None, xs)
    # uniform refined polygon: intervals 1 / 2^levels in the original parameter
    h = 1.0 / 2 ** levels
    count = len(Q) if closed or degree % 2 == 0 else len(Q) - 1
    after = curve_values(Q, degree, closed, np.full(count, h), xs) if degree in (2, 3) else \
        curve_values(Q, degree, closed, None, [x * 2 ** levels for x in xs])
    np.testing.assert_allclose(after, before, atol=1e-12)


@pytest.mark.parametrize("closed", [False, True])
@pytest.mark.parametrize("degree,zeros", [
    (2, ()), (2, (3,)), (2, (0,)), (2, (2, 6)),
    (3, ()), (3, (3,)), (3, (0,)), (3, (3, 4)), (3, (1, 5))])
def test_non_uniform_refinement_is_knot_insertion(degree, zeros, closed):
    n = 8
    P = integer_polygon(n, 2, seed=len(zeros) + degree)
    count = n if closed or degree == 2 else n - 1
    d = dyadic_intervals(count, seed=degree, zeros=zeros)
    a, b = C.parameter_range(n, degree, closed, d)
    xs = rational_samples(Fr(a), Fr(b))
    before = curve_values(P, degree, closed, d, xs)
    Q, d2 = P, d
    for _ in range(3):
        Q, d2 = C.refine(Q, degree, 1, closed, d2)
        np.testing.assert_allclose(curve_values(Q, degree, closed, d2, xs), before, atol=1e-12)
        # and the module's own evaluator, through its clamped / periodic limit B-spline
        np.testing.assert_allclose(C.evaluate(Q, [float(x) for x in xs], degree, closed, d2),
                                   before, atol=1e-12)
    # halves of zero are zero; an open quadratic keeps one half of its end points' intervals
    ends = 0 if closed or degree == 3 else sum(z in (0, n - 1) for z in zeros)
    assert np.count_nonzero(d2 == 0) == 8 * (len(zeros) - ends) + ends
    assert C.parameter_range(len(Q), degree, closed, d2) == pytest.approx((a, b))


@settings(max_examples=25, deadline=None)
@given(st.integers(2, 3), st.booleans(), st.integers(0, 10 ** 6),
       st.lists(st.integers(0, 6), max_size=2))
def test_non_uniform_refinement_random(degree, closed, seed, zero_at):
    n = 7
    count = n if closed or degree == 2 else n - 1
    zeros = sorted(set(z % count for z in zero_at))
    if degree == 2 and any((b - a) % count == 1 for a in zeros for b in zeros):
        zeros = zeros[:1]                          # two adjacent zeros break a quadratic
    d = dyadic_intervals(count, seed, zeros)
    P = integer_polygon(n, 3, seed % 97)
    a, b = C.parameter_range(n, degree, closed, d)
    xs = rational_samples(Fr(a), Fr(b), 11)
    Q, d2 = C.refine(P, degree, 2, closed, d)
    np.testing.assert_allclose(curve_values(Q, degree, closed, d2, xs),
                               curve_values(P, degree, closed, d, xs), atol=1e-11)


def test_spec_formulas_in_fractions():
    """SPEC §1 edge / vertex points and Q points, written out in exact arithmetic."""
    n = 7
    P = integer_polygon(n, 2, seed=11)
    d = dyadic_intervals(n, 5, zeros=(2,))
    Pf = [[Fr(v) for v in p] for p in P]
    df = [Fr(v) for v in d]
    D = lambda i: df[i % n]                        # noqa: E731
    Pt = lambda i: Pf[i % n]                       # noqa: E731

    def comb(*terms):
        return [sum(w * p[k] for w, p in terms) for k in range(2)]

    E = {}
    for i in range(-1, n):
        s = D(i - 1) + D(i) + D(i + 1)
        E[i] = comb(((D(i) + 2 * D(i + 1)) / (2 * s), Pt(i)),
                    ((2 * D(i - 1) + D(i)) / (2 * s), Pt(i + 1)))
    V = [comb((Fr(1, 2), Pt(i)), (D(i) / (2 * (D(i - 1) + D(i))), E[i - 1]),
              (D(i - 1) / (2 * (D(i - 1) + D(i))), E[i])) for i in range(n)]
    Q, d2 = C.refine(P, 3, 1, True, d)
    np.testing.assert_allclose(Q[0::2], np.array(V, dtype=float), atol=1e-13)
    np.testing.assert_allclose(Q[1::2], np.array([E[i] for i in range(n)], dtype=float),
                               atol=1e-13)
    np.testing.assert_array_equal(d2, np.repeat(d / 2, 2))
    # quadratic
    Q, d2 = C.refine(P, 2, 1, True, d)
    for i in range(n):
        s = 2 * (D(i) + D(i + 1))
        q0 = comb(((D(i) + 2 * D(i + 1)) / s, Pt(i)), (D(i) / s, Pt(i + 1)))
        q1 = comb((D(i + 1) / s, Pt(i)), ((2 * D(i) + D(i + 1)) / s, Pt(i + 1)))
        np.testing.assert_allclose(Q[2 * i], np.array(q0, dtype=float), atol=1e-13)
        np.testing.assert_allclose(Q[2 * i + 1], np.array(q1, dtype=float), atol=1e-13)
        assert d2[2 * i] == d[i] / 2 and d2[2 * i + 1] == d[(i + 1) % n] / 2


@pytest.mark.parametrize("degree", [2, 3])
@pytest.mark.parametrize("closed", [False, True])
def test_equal_intervals_give_the_uniform_scheme(degree, closed):
    P = integer_polygon(9, 3, seed=2)
    count = 9 if closed or degree == 2 else 8
    U, _ = C.refine(P, degree, 3, closed)
    for value in (1.0, 0.37, 5.0):
        N, d = C.refine(P, degree, 3, closed, np.full(count, value))
        np.testing.assert_allclose(N, U, atol=1e-12)
        np.testing.assert_allclose(d, value / 8)


def test_zero_interval_guards_are_the_uniform_weights():
    P = integer_polygon(6, 2, seed=8)
    d = np.array([1.0, 0.0, 0.0, 0.0, 1.0, 1.0])   # three zeros: 0/0 in E_2 and V_2, V_3
    Q, _ = C.refine(P, 3, 1, True, d)
    assert np.isfinite(Q).all()
    np.testing.assert_allclose(Q[5], (P[2] + P[3]) / 2, atol=1e-14)      # E_2 midpoint
    d = np.array([1.0, 0.0, 0.0, 1.0, 1.0, 1.0])      # quadratic 0/0 on segment 1
    Q, _ = C.refine(P, 2, 1, True, d)
    np.testing.assert_allclose(Q[2], 0.75 * P[1] + 0.25 * P[2], atol=1e-14)
    with pytest.raises(C.CurveError, match="breaks"):
        C.limit_bspline(P, 2, True, d)
    with pytest.raises(C.CurveError, match="breaks"):
        C.limit_bspline(P, 3, False, [1, 0, 0, 0, 1])


# ---- limit points, tangents and the limit B-spline ------------------------------------------
def test_uniform_cubic_limit_points_and_tangents():
    P = integer_polygon(8, 3, seed=5)
    L = C.limit_points(P, 3, closed=True)
    T = C.limit_tangents(P, 3, closed=True)
    prv, nxt = np.roll(P, 1, axis=0), np.roll(P, -1, axis=0)
    np.testing.assert_allclose(L, (prv + 4 * P + nxt) / 6, atol=1e-13)
    np.testing.assert_allclose(T, (nxt - prv) / 2, atol=1e-13)
    L = C.limit_points(P, 2, closed=True)                 # quadratic: (P-1 + 6 P + P+1) / 8
    np.testing.assert_allclose(L, (prv + 6 * P + nxt) / 8, atol=1e-13)


def test_non_uniform_cubic_limit_spec_formula():
    n = 7
    P = integer_polygon(n, 2, seed=9)
    d = dyadic_intervals(n, 4, zeros=(3,))
    D = lambda i: d[i % n]                              # noqa: E731
    Pt = lambda i: P[i % n]                             # noqa: E731
    L = C.limit_points(P, 3, True, d)
    T = C.limit_tangents(P, 3, True, d)
    for i in range(n):
        Lm = (D(i) * Pt(i - 1) + (D(i - 2) + D(i - 1)) * Pt(i)) / (D(i - 2) + D(i - 1) + D(i))
        Lp = ((D(i) + D(i + 1)) * Pt(i) + D(i - 1) * Pt(i + 1)) / (D(i - 1) + D(i) + D(i + 1))
        np.testing.assert_allclose(L[i], (D(i) * Lm + D(i - 1) * Lp) / (D(i - 1) + D(i)),
                                   atol=1e-12)
        np.testing.assert_allclose(T[i], 3 * (Lp - Lm) / (D(i - 1) + D(i)), atol=1e-12)


@pytest.mark.parametrize("degree,closed", [(3, False), (3, True), (5, False), (1, True)])
def test_refined_points_converge_to_the_limit_points(degree, closed):
    P = integer_polygon(7, 2, seed=degree)
    L = C.limit_points(P, degree, closed)
    levels = 9
    Q, _ = C.refine(P, degree, levels, closed)
    np.testing.assert_allclose(Q[::2 ** levels][:len(P)], L, atol=1e-5 * np.ptp(P))


@pytest.mark.parametrize("closed", [False, True])
@pytest.mark.parametrize("degree,intervals", [
    (1, None), (2, None), (3, None), (4, None), (5, None), (6, None),
    (2, "nu"), (3, "nu"), (2, "zero"), (3, "zero"), (3, "double zero")])
def test_limit_bspline_is_the_limit(degree, intervals, closed):
    n = 8
    P = integer_polygon(n, 3, seed=degree + 20)
    count = n if closed or degree == 2 else n - 1
    d = {None: None, "nu": dyadic_intervals(count, 1),
         "zero": dyadic_intervals(count, 2, zeros=(0,)),
         "double zero": dyadic_intervals(count, 3, zeros=(3, 4))}[intervals]
    deg, knots, poles = C.limit_bspline(P, degree, closed, d)
    assert deg == degree and np.all(np.diff(knots) >= 0)
    a, b = C.parameter_range(n, degree, closed, d)
    xs = rational_samples(Fr(a), Fr(b), 31)
    ref = curve_values(P, degree, closed, d, xs)
    x = np.array([float(v) for v in xs])
    _, mults = np.unique(knots, return_counts=True)
    if C.is_periodic(deg, knots, poles):
        assert closed and len(knots) == len(poles) + 1
        assert mults.max() <= degree
        T = knots[-1] - knots[0]
        t = np.concatenate([knots[-degree - 1:-1] - T, knots, knots[1:degree + 1] + T])
        spline = BSpline(t, np.concatenate([poles, poles[:degree]]), degree,
                         extrapolate="periodic")
    else:
        assert len(knots) == len(poles) + degree + 1
        assert mults[0] == mults[-1] == degree + 1 and mults[1:-1].max(initial=0) <= degree
        spline = BSpline(knots, poles, degree)
        if closed:
            x = knots[0] + np.mod(x - knots[0], knots[-1] - knots[0])
            np.testing.assert_allclose(poles[0], poles[-1], atol=1e-12)
        else:
            assert (knots[0], knots[-1]) == (a, b)
            np.testing.assert_allclose(poles[[0, -1]], ref[[0, -1]], atol=1e-12)
    np.testing.assert_allclose(spline(x), ref, atol=1e-11)
    if not closed and degree % 2:                          # odd degree: ends at the end points
        np.testing.assert_allclose(poles[[0, -1]], P[[0, -1]], atol=1e-12)


def test_uniform_open_limit_is_the_plain_bspline():
    """Chaikin's open limit is the quadratic B-spline of the points over its full spans; the
    cubic's is the B-spline of the polygon extended by 2 P_0 - P_1 (the natural end)."""
    P = integer_polygon(7, 2, seed=12)
    x = np.linspace(0, 5, 41)
    plain = BSpline(np.arange(-2.0, 8.0), P, 2)               # knots 0..n+l shifted: t_2 = 0
    np.testing.assert_allclose(C.evaluate(P, x, 2), plain(x), atol=1e-12)
    ext = np.vstack([2 * P[0] - P[1], P, 2 * P[-1] - P[-2]])
    cubic = BSpline(np.arange(-3.0, 10.0), ext, 3)
    x = np.linspace(0, 6, 41)
    np.testing.assert_allclose(C.evaluate(P, x, 3), cubic(x), atol=1e-12)
    second = C.evaluate(P, [0.0, 6.0], 3, derivative=2)
    np.testing.assert_allclose(second, 0.0, atol=1e-12)      # natural ends


def test_pinned_even_degree_starts_at_the_end_points():
    P = integer_polygon(6, 2, seed=13)
    for degree in (2, 4):
        Q, _ = C.pinned(P, degree)
        _, _, poles = C.limit_bspline(Q, degree)
        np.testing.assert_allclose(poles[[0, -1]], P[[0, -1]], atol=1e-12)
    Q, d = C.pinned(P, 2, np.arange(1.0, 7.0))
    np.testing.assert_array_equal(d, [1, 1, 2, 3, 4, 5, 6, 6])
    np.testing.assert_allclose(C.limit_bspline(Q, 2, False, d)[2][0], P[0], atol=1e-12)
    Q, _ = C.pinned(P, 3)
    np.testing.assert_array_equal(Q, P)


def test_part_arguments():
    P = integer_polygon(6, 2, seed=14)
    poles, mults, knots, periodic, degree = C.part_arguments(*C.limit_bspline(P, 3, True))
    assert periodic and poles.shape == (6, 3) and mults.sum() - mults[-1] == 6
    poles, mults, knots, periodic, degree = C.part_arguments(*C.limit_bspline(P, 3))
    assert not periodic and mults.sum() == len(poles) + 4 and (mults[0], mults[-1]) == (4, 4)


def test_stencils_compose_the_levels():
    P = integer_polygon(6, 3, seed=15)
    d = dyadic_intervals(6, 6, zeros=(2,))
    S, dS = C.stencils(6, 3, 3, True, d)
    Q, dQ = C.refine(P, 3, 3, True, d)
    np.testing.assert_allclose(S @ P, Q, atol=1e-13)
    np.testing.assert_array_equal(dS, dQ)
    np.testing.assert_allclose(np.asarray(S.sum(axis=1)).ravel(), 1.0, atol=1e-13)


# ---- errors -------------------------------------------------------------------------------
@pytest.mark.parametrize("kwargs,match", [
    (dict(degree=0), "degree"), (dict(degree=2.5), "degree"),
    (dict(degree=3, intervals=[1, 1]), "expected 4 intervals"),
    (dict(degree=2, intervals=[1, 1, 1, 1]), "expected 5 intervals"),
    (dict(degree=3, intervals=[1, -1, 1, 1]), ">= 0"),
    (dict(degree=3, intervals=[1, np.nan, 1, 1]), ">= 0"),
    (dict(degree=3, intervals=[0, 0, 0, 0]), "all knot intervals are zero"),
    (dict(degree=4, intervals=[1, 1, 1, 1, 1]), "degree 2"),
    (dict(degree=3, levels=-1), "levels")])
def test_bad_requests(kwargs, match):
    P = integer_polygon(5, 2)
    with pytest.raises(C.CurveError, match=match):
        C.refine(P, **kwargs)
    assert issubclass(C.CurveError, CageError)


def test_bad_polygons():
    with pytest.raises(C.CurveError, match="at least 3"):
        C.refine([[0, 0], [1, 0]], 2)
    with pytest.raises(C.CurveError, match="at least 3"):
        C.refine([[0, 0], [1, 0]], 3, closed=True)
    with pytest.raises(C.CurveError, match="NaN"):
        C.refine([[0, 0], [np.inf, 0], [1, 1]], 3)
    Q, _ = C.refine([[0, 0], [2, 0]], 3, 2)                 # two points: a straight cubic
    np.testing.assert_allclose(Q[:, 0], np.linspace(0, 2, 5), atol=1e-14)


def test_large_closed_curve():
    """A long closed polygon refines to the counts expected (its speed is in benchmarks/)."""
    P = np.random.default_rng(0).normal(size=(100_000, 3))
    Q, d = C.refine(P, 3, 2, True, np.ones(100_000))
    assert len(Q) == 400_000 and len(d) == 400_000
    assert np.allclose(d, 0.25)
