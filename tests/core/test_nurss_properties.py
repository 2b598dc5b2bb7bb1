"""Property-based checks of both NURSS schemes: any non-negative spacings (many zeros) on random
cages give finite points, limits and normals; stencil rows sum to 1; levels compose."""

import warnings

import numpy as np
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from SubdivWorkbench.core import Cage, CageError, make_subdivider

from .shapes import CUBE_FACES, CUBE_POINTS, mixed_cage, open_grid, torus

SCHEMES = {"nurss-cubic": make_subdivider("nurss-cubic"),
           "nurss-quadratic/halve": make_subdivider("nurss-quadratic", knot_update="halve"),
           "nurss-quadratic/average": make_subdivider("nurss-quadratic", knot_update="average")}


def _fan(n):
    """An n-gon fan around a centre vertex (a disc: boundary, one n-valent vertex)."""
    ang = 2 * np.pi * np.arange(n) / n
    pts = np.vstack([[0, 0, 0.3], np.stack([np.cos(ang), np.sin(ang), 0 * ang], 1)])
    return pts, [(0, 1 + k, 1 + (k + 1) % n) for k in range(n)]


TEMPLATES = [lambda: (CUBE_POINTS, CUBE_FACES), mixed_cage, lambda: open_grid(5, 4),
             lambda: torus(4, 4), lambda: _fan(5)]


@st.composite
def cages(draw):
    pts, faces = TEMPLATES[draw(st.integers(0, len(TEMPLATES) - 1))]()
    pts = np.asarray(pts, float)
    faces = list(faces)
    if len(faces) > 6 and draw(st.booleans()):               # open it up: drop a face
        faces.pop(draw(st.integers(0, len(faces) - 1)))
    seed = draw(st.integers(0, 2 ** 31 - 1))
    rng = np.random.default_rng(seed)
    pts = pts + 0.15 * rng.standard_normal(pts.shape)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            base = Cage(pts, faces)
        except CageError:
            assume(False)
    values = st.sampled_from([0.0, 0.0, 0.0, 0.0, 1e-9, 0.25, 1.0, 1.0, 3.0, 40.0])
    K = np.array(draw(st.lists(values, min_size=2 * base.n_edges, max_size=2 * base.n_edges)),
                 float).reshape(-1, 2)
    boundary = draw(st.sampled_from(["edge-only", "edge-and-corner"]))
    return base, K, boundary


def _cage(base, K, cubic, boundary):
    K = np.repeat(K[:, :1], 2, axis=1) if cubic else K
    return Cage.from_topology(base.points, base.topology, edge_knots=K.copy(), boundary=boundary)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(cages(), st.sampled_from(sorted(SCHEMES)))
def test_no_nan_or_inf_for_any_spacing(data, scheme):
    base, K, boundary = data
    sub = SCHEMES[scheme]
    cage = _cage(base, K, scheme == "nurss-cubic", boundary)
    out = sub.refine(cage, 2)
    assert np.isfinite(out.points).all()
    assert np.isfinite(out.edge_knots).all() and (out.edge_knots >= 0).all()
    lim = sub.refine(cage, 1, limit=True)
    assert np.isfinite(lim.points).all() and np.isfinite(lim.normals).all()
    lim0 = sub.refine(cage, 0, limit=True)
    assert np.isfinite(lim0.points).all() and np.isfinite(lim0.normals).all()
    # affine invariance: every stencil row sums to 1 (also the limit rows)
    S = sub.stencils(cage, 2, limit=True)
    assert np.abs(np.asarray(S.sum(axis=1)).ravel() - 1.0).max() < 1e-9
    # the limit stays near the refined points (a loose bound: weights are bounded)
    size = max(cage.bounding_size(), 1e-9)
    assert np.abs(lim.points - sub.refine(cage, 1).points).max() < 2.0 * size


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(cages(), st.sampled_from(sorted(SCHEMES)))
def test_levels_compose(data, scheme):
    base, K, boundary = data
    sub = SCHEMES[scheme]
    cage = _cage(base, K, scheme == "nurss-cubic", boundary)
    two = sub.refine(cage, 2)
    again = sub.refine(sub.refine(cage, 1), 1)
    assert np.array_equal(two.points, again.points)
    assert np.array_equal(two.edge_knots, again.edge_knots)


@settings(max_examples=25, deadline=None)
@given(st.integers(0, len(TEMPLATES) - 1), st.floats(0.01, 100.0), st.sampled_from(sorted(SCHEMES)))
def test_scaling_all_intervals_changes_nothing(template, scale, scheme):
    pts, faces = TEMPLATES[template]()
    base = Cage(pts, faces)
    rng = np.random.default_rng(template)
    K = rng.uniform(0.0, 2.0, (base.n_edges, 2))
    K[rng.random(K.shape) < 0.3] = 0.0
    sub = SCHEMES[scheme]
    a = sub.refine(_cage(base, K, scheme == "nurss-cubic", "edge-only"), 2, limit=True)
    b = sub.refine(_cage(base, scale * K, scheme == "nurss-cubic", "edge-only"), 2, limit=True)
    assert np.abs(a.points - b.points).max() < 1e-9
