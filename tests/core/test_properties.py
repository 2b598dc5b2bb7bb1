"""Counts, Euler characteristic, manifoldness, affine invariance, symmetry, stencils (SPEC §8, §10)
for the uniform schemes."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from SubdivWorkbench.core import Cage, make_subdivider, subdivide
from SubdivWorkbench.core.topology import Topology

from .shapes import CUBE_FACES, CUBE_POINTS, mixed_cage, open_grid, torus

UNIFORM = ("catmull-clark", "doo-sabin")


def cages():
    return {"cube": Cage(CUBE_POINTS, CUBE_FACES), "ring": Cage(*torus()),
            "mixed": Cage(*mixed_cage()), "grid": Cage(*open_grid())}


@pytest.mark.parametrize("scheme, cage, counts", [
    ("doo-sabin", "cube", (384, 6144)), ("catmull-clark", "cube", (386, 6146)),
    ("doo-sabin", "ring", (1024, 16384)), ("catmull-clark", "ring", (1024, 16384))])
def test_thesis_vertex_counts(scheme, cage, counts):
    c = cages()[cage]
    got = tuple(subdivide(c, scheme, L).n_vertices for L in (3, 5))
    assert got == counts


@pytest.mark.parametrize("scheme", UNIFORM)
@pytest.mark.parametrize("name", ["cube", "ring", "mixed", "grid"])
def test_euler_and_manifold_preserved_each_level(scheme, name):
    c = cages()[name]
    sub = make_subdivider(scheme)
    chi = c.euler_characteristic
    boundary_loops_edges = len(c.boundary_edges) > 0
    cur = c
    for level in range(1, 4):
        cur = sub.refine(cur, 1)
        assert cur.euler_characteristic == chi
        assert sub.estimate(c, level) == cur.n_vertices
        # the faces alone, re-validated from scratch, form a consistent 2-manifold
        t = Topology.from_faces(cur.n_vertices, cur.face_offsets, cur.face_indices)
        assert t.n_edges == cur.n_edges
        assert (len(cur.boundary_edges) > 0) == boundary_loops_edges
        assert cur.genus() == c.genus()


def test_catmull_clark_makes_all_quads():
    c = Cage(*mixed_cage())
    assert set(c.face_sizes.tolist()) == {3, 4, 5}
    assert set(subdivide(c, "catmull-clark", 1).face_sizes.tolist()) == {4}


def test_doo_sabin_faces_are_f_e_v_faces():
    c = Cage(*mixed_cage())
    out = subdivide(c, "doo-sabin", 1)
    # F-faces keep the sizes, E-faces are quads, V-faces have the valence as size
    expect = sorted(c.face_sizes.tolist() + [4] * c.n_edges + c.valence.tolist())
    assert sorted(out.face_sizes.tolist()) == expect


@pytest.mark.parametrize("scheme", UNIFORM)
@pytest.mark.parametrize("limit", [False, True])
def test_stencils_reproduce_refine(scheme, limit):
    c = Cage(*mixed_cage(), sharpness={(0, 1): float("inf")})
    sub = make_subdivider(scheme)
    S = sub.stencils(c, 3, limit=limit)
    out = sub.refine(c, 3, limit=limit)
    assert S.shape == (out.n_vertices, c.n_vertices)
    assert np.allclose(S.sum(axis=1), 1.0, atol=1e-12)
    assert np.abs(S @ c.points - out.points).max() < 1e-12
    # moved cage points: the same stencils give a fresh refine
    moved = c.points + np.random.default_rng(0).normal(size=c.points.shape)
    fresh = sub.refine(c.with_points(moved), 3, limit=limit)
    assert np.abs(S @ moved - fresh.points).max() < 1e-12
    plan = sub.plan(c, 3, limit=limit)
    pos, normals = plan.apply(moved)
    assert np.abs(pos - fresh.points).max() < 1e-12
    if limit:
        assert np.abs(normals - fresh.normals).max() < 1e-12


@settings(max_examples=25, deadline=None)
@given(st.sampled_from(UNIFORM), st.integers(0, 3),
       st.lists(st.floats(-3, 3), min_size=12, max_size=12))
def test_affine_invariance(scheme, seed, coeffs):
    A = np.array(coeffs[:9]).reshape(3, 3) + 4 * np.eye(3)
    b = np.array(coeffs[9:])
    pts, faces = open_grid(5, 4, seed=seed) if seed % 2 else mixed_cage()
    c = Cage(pts, faces)
    out = subdivide(c, scheme, 2, limit=True)
    moved = subdivide(Cage(pts @ A.T + b, faces), scheme, 2, limit=True)
    assert np.abs(moved.points - (out.points @ A.T + b)).max() < 1e-9 * (1 + np.abs(A).max())
    # normals transform with the inverse transpose (up to orientation by det A)
    n = out.normals @ np.linalg.inv(A)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    assert np.abs(np.abs(np.einsum("ij,ij->i", n, moved.normals)) - 1).max() < 1e-6


@pytest.mark.parametrize("scheme", UNIFORM)
def test_symmetric_cage_gives_symmetric_result(scheme):
    # the cube stretched along x is symmetric under x -> 1 - x and y <-> z
    pts = CUBE_POINTS * [2.0, 1.0, 1.0]
    c = Cage(pts, CUBE_FACES)
    out = subdivide(c, scheme, 3, limit=True).points
    def canonical(p):
        p = np.round(p, 9) + 0.0
        return p[np.lexsort(p.T[::-1])]

    for mirror in (lambda p: p * [-1, 1, 1] + [2, 0, 0], lambda p: p[:, [0, 2, 1]]):
        assert np.abs(canonical(out) - canonical(mirror(out))).max() < 1e-8


@pytest.mark.parametrize("scheme", UNIFORM)
def test_refine_twice_equals_refine_two_levels(scheme):
    c = Cage(*mixed_cage(), sharpness={(5, 6): float("inf")})
    sub = make_subdivider(scheme)
    a = sub.refine(sub.refine(c, 1), 1)
    b = sub.refine(c, 2)
    assert np.array_equal(a.face_indices, b.face_indices)
    assert np.abs(a.points - b.points).max() < 1e-13
    assert a.sharpness == b.sharpness
