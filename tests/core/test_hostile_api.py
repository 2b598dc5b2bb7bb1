"""Hostile Python-API arguments, levels, limits and extreme values (issue 13).

Every bad argument must raise :class:`CageError` naming the item (never be reinterpreted); the
output-size guard must answer at once, in bytes for the path taken; extreme coordinates and knot
intervals must give finite results that match the unit-scale ones (scale invariance is the
independent reference).
"""

import functools
import math
import time
import warnings

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from SubdivWorkbench.core import Cage, CageError, make_subdivider, set_output_limit, subdivide
from SubdivWorkbench.core.schemes.base import OUTPUT_LIMIT, check_levels
from tests.core.shapes import CUBE_FACES, CUBE_POINTS

FUZZ = settings(max_examples=40, deadline=2000)
SCHEMES = ["catmull-clark", "doo-sabin", "nurss-quadratic", "nurss-cubic"]


def cube(**kw):
    return Cage(CUBE_POINTS, CUBE_FACES, **kw)


# ---- faces, points, keys, holes ----------------------------------------------------------------
@pytest.mark.parametrize("faces, named", [
    (np.array(CUBE_FACES, float) + 0.7, "not a vertex index"),
    (np.array(CUBE_FACES) > 2, "booleans"),
    (np.array(CUBE_FACES).astype(str), "strings"),
    (["0132", "4675", "0451", "2376", "0264", "1573"], "face 0"),
    ([[0, 1, 3, True]] + CUBE_FACES[1:], "face 0"),
    ([[0, 1, 3, 2.5]] + CUBE_FACES[1:], "face 0"),
    (CUBE_FACES[:5] + [[1, 5, 7, 10 ** 30]], "face 5"),
    ((np.array([0, 4, 8]), np.array([0, 1, 3, 2, 4, 6, 7, 5], float) + 0.5), "face indices"),
    ((np.array([0, 4, 9]), np.arange(8)), "offsets"),
    ("0132", "string"),
])
def test_bad_faces_are_refused_naming_the_item(faces, named):
    with pytest.raises(CageError, match=named):
        Cage(CUBE_POINTS, faces)


def test_integral_float_faces_are_the_same_cage():
    assert Cage(CUBE_POINTS, np.array(CUBE_FACES, float)).faces == cube().faces


@pytest.mark.parametrize("points, named", [
    (CUBE_POINTS + 1e-3j, "complex"),
    (np.ma.masked_array(CUBE_POINTS, mask=CUBE_POINTS > 0.5), "masked"),
    (CUBE_POINTS.astype(str), "strings"),
    (CUBE_POINTS > 0.5, "booleans"),
    (np.array([[0, 0, 0]] * 7 + [[0, 0, "x"]], dtype=object), "real numbers"),
])
def test_bad_points_are_refused(points, named):
    with pytest.raises(CageError, match=named):
        Cage(points, CUBE_FACES)


def test_with_points_refuses_complex_and_masked_points():
    for bad in (CUBE_POINTS + 1j, np.ma.masked_array(CUBE_POINTS, mask=CUBE_POINTS > 0.5)):
        with pytest.raises(CageError):
            cube().with_points(bad)


bad_keys = st.one_of(
    st.tuples(st.integers(0, 7), st.integers(0, 7), st.integers(0, 7)),
    st.tuples(st.floats(0.1, 6.9).filter(lambda v: v != int(v)), st.integers(0, 7)),
    st.text(alphabet="0123456789", min_size=1, max_size=3),
    st.tuples(st.booleans(), st.integers(0, 7)),
    st.tuples(st.integers(2 ** 63, 2 ** 70), st.integers(0, 7)),
    st.just((0,)), st.just("0_1"), st.just("a-b"))


@FUZZ
@given(bad_keys, st.sampled_from(["sharpness", "knots"]))
def test_edge_keys_that_are_not_vertex_pairs_are_refused(key, what):
    with pytest.raises(CageError, match=what if what == "sharpness" else "knots"):
        cube(**{what: {key: 1.0}})


@FUZZ
@given(st.sampled_from([(0, 1), (0, 4), (1, 3)]), st.floats(0, 9), st.floats(0, 9))
def test_one_edge_given_twice_with_different_values_is_refused(edge, a, b):
    i, j = edge
    if a == b:
        assert cube(sharpness={f"{i}-{j}": a, (j, i): b}).edge_sharpness.max() == a
        return
    with pytest.raises(CageError, match="twice"):
        cube(sharpness={f"{i}-{j}": a, (j, i): b})
    with pytest.raises(CageError, match="twice"):
        cube(knots={(i, j): a, f"{i}-{j}": b})


@pytest.mark.parametrize("value", ["2", True, 1 + 1j, None, [1.0]])
def test_values_must_be_real_numbers(value):
    with pytest.raises(CageError, match="not a number"):
        cube(sharpness={(0, 1): value})
    with pytest.raises(CageError, match="not a number"):
        cube(corner_sharpness={0: value})


@pytest.mark.parametrize("holes, expected", [
    (np.array([0]), [0]), (np.array([0, 2]), [0, 2]), ([3], [3]), ({1, 4}, [1, 4]), ((), []),
])
def test_holes_arrays_are_honoured(holes, expected):
    assert np.flatnonzero(cube(holes=holes).face_holes).tolist() == expected


@pytest.mark.parametrize("holes", [np.array([0.5]), np.array([True]), "0", 3, np.array([[0]]),
                                   [6], [-1], [[], [0]]])
def test_bad_holes_are_refused(holes):
    with pytest.raises(CageError, match="hole"):
        cube(holes=holes)


# ---- levels -------------------------------------------------------------------------------------
bad_levels = st.one_of(st.none(), st.text(max_size=4), st.just(float("nan")),
                       st.just(float("inf")), st.floats(0.01, 5).filter(lambda v: v != int(v)),
                       st.integers(max_value=-1), st.booleans(), st.just(2 + 0j),
                       st.integers(65, 10 ** 30))


@FUZZ
@given(bad_levels, st.sampled_from(SCHEMES + ["loop"]))
def test_bad_levels_are_refused_at_once(levels, scheme):
    t0 = time.perf_counter()
    with pytest.raises(CageError, match="levels"):
        make_subdivider(scheme).refine(cube(), levels)
    assert time.perf_counter() - t0 < 1.0


@pytest.mark.parametrize("levels, expected", [(2, 2), (np.int64(3), 3), (2.0, 2)])
def test_whole_levels_are_accepted(levels, expected):
    assert check_levels(levels) == expected


def test_a_huge_estimate_is_immediate_and_refused():
    sub = make_subdivider("catmull-clark")
    t0 = time.perf_counter()
    assert sub.estimate(cube(), 10 ** 9) > 2 ** 62
    with pytest.raises(CageError, match="output size"):
        sub.refine(cube(), 60)
    assert time.perf_counter() - t0 < 0.5


def test_the_estimate_is_exact_where_it_is_small():
    # Catmull-Clark on the cube: V' = V + E + F, E' = 2E + H, F' = H, H' = 4H (independent count)
    v, e, f, h = 8, 12, 6, 24
    sub = make_subdivider("catmull-clark")
    for k in range(1, 12):
        v, e, f, h = v + e + f, 2 * e + h, h, 4 * h
        assert sub.estimate(cube(), k) == v


# ---- memory guard -------------------------------------------------------------------------------
@functools.lru_cache(maxsize=None)
def pillow(n):
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    p = np.stack([np.cos(t), np.sin(t), 0 * t], 1)
    return Cage(p, [list(range(n)), list(range(n))[::-1]])


@functools.lru_cache(maxsize=None)
def cone(n):
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    p = np.vstack([np.stack([np.cos(t), np.sin(t), 0 * t], 1), [[0, 0, 1]]])
    tris = np.column_stack([np.arange(n), (np.arange(n) + 1) % n, np.full(n, n)]).ravel()
    indices = np.concatenate([tris, np.arange(n)[::-1]])
    offsets = np.concatenate([np.arange(n + 1) * 3, [4 * n]])
    return Cage(p, (offsets, indices))


@pytest.mark.parametrize("make, n", [(pillow, 10_000), (cone, 100_000)])
@pytest.mark.parametrize("scheme", SCHEMES)
def test_huge_faces_and_valences_are_refused_up_front_in_bytes(make, n, scheme):
    cage = make(n)
    t0 = time.perf_counter()
    with pytest.raises(CageError, match="GiB|cubic"):
        make_subdivider(scheme).refine(cage, 1, limit=True)
    assert time.perf_counter() - t0 < 2.0


def test_the_memory_limit_is_a_setting():
    sub = make_subdivider("catmull-clark")
    need = sub.memory(cube(), 5, limit=True)
    old = set_output_limit(bytes=need - 1)
    try:
        with pytest.raises(CageError, match="memory limit"):
            sub.refine(cube(), 5, limit=True)
        assert sub.refine(cube(), 5).n_vertices == sub.estimate(cube(), 5)   # no limit: cheaper
        set_output_limit(bytes=need)
        assert sub.refine(cube(), 5, limit=True).n_vertices == sub.estimate(cube(), 5)
    finally:
        set_output_limit(*old)
    for bad in (0, -1, float("nan"), "1G", True):
        with pytest.raises(CageError):
            set_output_limit(bytes=bad)
    assert (OUTPUT_LIMIT["points"], OUTPUT_LIMIT["bytes"], OUTPUT_LIMIT["slow_ring"]) == old


def test_cubic_time_limit_masks_are_refused_above_the_ring_setting():
    cage = pillow(700)
    sub = make_subdivider("nurss-cubic")
    t0 = time.perf_counter()
    with pytest.raises(CageError, match="cubic"):
        sub.refine(cage, 1, limit=True)
    assert time.perf_counter() - t0 < 1.0
    assert sub.refine(cage, 1).n_vertices == sub.estimate(cage, 1)       # no limit: fast
    old = set_output_limit(slow_ring=40)
    try:
        with pytest.raises(CageError, match="slow_ring"):
            sub.refine(pillow(41), 1, limit=True)
        assert sub.refine(pillow(40), 1, limit=True).n_vertices == 82
    finally:
        set_output_limit(*old)


def test_the_memory_model_is_an_upper_bound_of_the_measured_peak():
    import tracemalloc
    for scheme in SCHEMES:
        for cage, levels, limit in ((cube(), 5, True), (pillow(300), 1, True), (cube(), 5, False)):
            sub = make_subdivider(scheme)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                sub.refine(cage, 1, limit=limit)     # compiled kernels loaded once, not traced
                tracemalloc.start()
                sub.refine(cage, levels, limit=limit)
            peak = tracemalloc.get_traced_memory()[1]
            tracemalloc.stop()
            assert peak < sub.memory(cage, levels, limit), (scheme, levels, limit)


# ---- extreme values: scale-free, finite ----------------------------------------------------------
@FUZZ
@given(st.integers(-1000, 1000), st.sampled_from(["nurss-cubic", "nurss-quadratic"]),
       st.booleans())
def test_knot_intervals_are_scale_free(exponent, scheme, limit):
    rng = np.random.default_rng(7)
    base = cube()
    d = rng.uniform(0.5, 2.0, base.n_edges)
    ev = base.edges.tolist()
    unit = {(i, j): v for (i, j), v in zip(ev, d)} | {(j, i): v for (i, j), v in zip(ev, d)}
    scaled = {k: math.ldexp(v, exponent) for k, v in unit.items()}
    ref = subdivide(cube(knots=unit), scheme, 2, limit=limit)
    got = subdivide(cube(knots=scaled, default_knot=math.ldexp(1.0, exponent)), scheme, 2,
                    limit=limit)
    assert np.isfinite(got.points).all()
    np.testing.assert_allclose(got.points, ref.points, rtol=0, atol=1e-9)
    # the output keeps the intervals it was given, in their own scale
    assert got.default_knot == math.ldexp(1.0, exponent)


@pytest.mark.parametrize("scale", [1e-310, 1e-200, 1e200, 1e300])
@pytest.mark.parametrize("scheme", ["nurss-cubic", "nurss-quadratic"])
def test_extreme_uniform_knots_give_the_uniform_surface(scale, scheme):
    ev = cube().edges.tolist()
    kn = {(i, j): scale for i, j in ev} | {(j, i): scale for i, j in ev}
    ref = subdivide(cube(), scheme, 2, limit=True)
    got = subdivide(cube(knots=kn, default_knot=scale), scheme, 2, limit=True)
    np.testing.assert_allclose(got.points, ref.points, atol=1e-9)


def test_knots_spanning_too_far_are_refused_not_nan():
    kn = {(0, 1): 1e-310, (1, 0): 1e-310, (4, 5): 1e200, (5, 4): 1e200}
    with pytest.raises(CageError, match="span"):
        subdivide(cube(knots=kn), "nurss-cubic", 1)


@pytest.mark.parametrize("scale", [1e300, 1e-300, 1e-315])
@pytest.mark.parametrize("scheme", SCHEMES + ["loop"])
def test_extreme_coordinates_give_finite_unit_normals(scale, scheme, tmp_path):
    from tests.core.shapes import mixed_cage
    if scheme == "loop":
        cage = Cage(CUBE_POINTS, Cage(CUBE_POINTS, CUBE_FACES).triangles())
    else:
        pts, faces = mixed_cage()
        cage = Cage(pts, faces)
    ref = subdivide(cage, scheme, 2, limit=True)
    got = subdivide(cage.with_points(cage.points * scale), scheme, 2, limit=True)
    assert np.isfinite(got.points).all() and np.isfinite(got.normals).all()
    np.testing.assert_allclose(np.linalg.norm(got.normals, axis=1), 1.0, atol=1e-9)
    tol = 1e-9 if scale > 1e-310 else 0.05              # subnormal coordinates: few digits
    np.testing.assert_allclose(got.normals, ref.normals, atol=tol)
    out = tmp_path / "x.obj"
    got.write(str(out))
    assert "nan" not in out.read_text() and "inf" not in out.read_text()


# ---- anything at all: a Cage or a CageError, never another exception -----------------------------
scalars = st.one_of(st.integers(-3, 10), st.integers(2 ** 62, 2 ** 70), st.floats(),
                    st.booleans(), st.text(max_size=3), st.none(), st.complex_numbers())
face_lists = st.one_of(
    st.lists(st.lists(st.integers(-2, 9), min_size=0, max_size=5), max_size=8),
    st.lists(st.lists(scalars, max_size=4), max_size=4),
    st.lists(scalars, max_size=4), scalars,
    st.builds(lambda a: np.array(a), st.lists(st.lists(st.integers(0, 8), min_size=3,
                                                       max_size=3), min_size=1, max_size=6)))
edge_keys = st.one_of(st.sampled_from([(0, 1), (1, 0), "0-1", "1-0", (0, 4), (2, 3), "3-2"]),
                      st.tuples(scalars, scalars), scalars)
mappings = st.one_of(st.none(), st.dictionaries(edge_keys, st.one_of(st.floats(0, 12), scalars),
                                                max_size=3), scalars)


@settings(max_examples=150, deadline=2000)
@given(st.one_of(st.just(CUBE_FACES), face_lists), mappings, mappings, mappings,
       st.one_of(st.none(), face_lists))
def test_any_arguments_give_a_cage_or_a_cage_error(faces, sharp, corner, knots, holes):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            Cage(CUBE_POINTS, faces, sharpness=sharp, corner_sharpness=corner, knots=knots,
                 holes=holes)
        except CageError:
            pass
