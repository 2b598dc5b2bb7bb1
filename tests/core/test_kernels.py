"""Compiled kernels (numba) against the sparse matrices they apply: scipy's products, the composed
stencil matrix, numpy's cross product; and the per-user kernel cache."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest
import scipy.sparse as sp

from SubdivWorkbench.core import Cage, CageError, available_schemes, make_subdivider
from SubdivWorkbench.core.schemes._true_limit import exact_limit_masks
from SubdivWorkbench.core.stencils import csr_apply, limit_apply

from .shapes import CUBE_FACES, CUBE_POINTS, mixed_cage, open_grid, tri_grid

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@pytest.mark.parametrize("index", [np.int32, np.int64])
@pytest.mark.parametrize("cols", [1, 3, 5])
def test_csr_apply_is_scipys_product(index, cols):
    rng = np.random.default_rng(cols)
    m = sp.random(300, 200, density=0.03, random_state=1, format="csr")
    m.indices = m.indices.astype(index)
    m.indptr = m.indptr.astype(index)
    x = rng.standard_normal((200, cols))
    np.testing.assert_allclose(csr_apply(m, x), m @ x, rtol=0, atol=1e-13)
    assert csr_apply(m, x[:, 0]).shape == (300, 1)
    with pytest.raises(ValueError):
        csr_apply(m, x[:10])


def _cages():
    p, f = mixed_cage()
    yield "mixed", Cage(p, f)
    yield "grid", Cage(*open_grid())
    yield "crease-cube", Cage(CUBE_POINTS, CUBE_FACES, sharpness={(0, 1): 1.5, (1, 3): np.inf},
                              corner_sharpness={6: 2.0})
    yield "tri", Cage(*tri_grid(4, 3))


@pytest.mark.parametrize("scheme", available_schemes())
@pytest.mark.parametrize("limit", [False, True])
def test_plan_apply_is_the_composed_matrix(scheme, limit):
    """Level by level through the kernels = the composed stencil matrix (scipy) at once."""
    rng = np.random.default_rng(0)
    for name, cage in _cages():
        sub = make_subdivider(scheme)
        try:
            plan = sub.plan(cage, 2, limit=limit)
        except CageError:                  # a scheme refusing a cage (Loop on quads)
            continue
        pts = cage.points + 0.1 * rng.standard_normal(cage.points.shape)
        pos, normals = plan.apply(pts)
        scale = np.abs(pts).max()
        np.testing.assert_allclose(pos, plan.matrix() @ pts, rtol=0, atol=1e-12 * scale,
                                   err_msg=f"{scheme} {name}")
        np.testing.assert_array_equal(plan.positions(pts)[0], pos)      # without normals
        if limit:
            L, T1, T2 = plan.limit
            last = pts
            for s in plan.steps:
                last = s.matrix() @ last
            n = np.cross(T1 @ last, T2 @ last)
            length = np.linalg.norm(n, axis=1, keepdims=True)
            ok = length[:, 0] > 1e-9 * scale ** 2
            np.testing.assert_allclose(normals[ok], (n / np.where(length > 0, length, 1))[ok],
                                       rtol=0, atol=1e-10, err_msg=f"{scheme} {name}")
            assert np.allclose(np.linalg.norm(normals[ok], axis=1), 1.0)


@pytest.mark.parametrize("scheme", available_schemes())
def test_limit_masks_are_the_plans(scheme):
    """``limit_masks`` of any cage (n-gons too) are the masks a plan applies (with the true
    limits where semi-sharpness has not decayed)."""
    for name, cage in _cages():
        sub = make_subdivider(scheme)
        try:
            plan = sub.plan(cage, 0, limit=True)
        except CageError:
            continue
        masks = exact_limit_masks(sub, cage, sub.limit_masks(cage))
        for a, b in zip(masks, plan.limit):
            assert abs(a - b).max() == 0, (scheme, name)


def test_limit_apply_zero_tangents_give_zero_normals():
    L = sp.identity(3, format="csr")
    Z = sp.csr_matrix((3, 3))
    pos, nrm = limit_apply(L, Z, Z, np.arange(9.0).reshape(3, 3))
    assert (nrm == 0).all() and (pos == np.arange(9.0).reshape(3, 3)).all()


def test_kernels_compile_once_into_a_per_user_cache(tmp_path):
    """A fresh process with a warm cache loads the kernels instead of compiling them."""
    code = ("import json, sys; sys.path.insert(0, %r)\n"
            "from SubdivWorkbench.core import _jit, subdivide, Cage\n"
            "from SubdivWorkbench.core.schemes.catmull_clark import _level_rows as kernel\n"
            "import numpy as np\n"
            "c = Cage(np.array(%r, float), %r)\n"
            "subdivide(c, 'catmull-clark', 2, limit=True)\n"
            "print(json.dumps([_jit.CACHE_DIR, sum(kernel.stats.cache_hits.values()),"
            " sum(kernel.stats.cache_misses.values())]))"
            % (ROOT, CUBE_POINTS.tolist(), CUBE_FACES))
    env = dict(os.environ, SUBDIV_NUMBA_CACHE_DIR=str(tmp_path / "numba"))
    runs = []
    for _ in range(2):
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                             check=True)
        runs.append(json.loads(out.stdout.strip().splitlines()[-1]))
    assert runs[0][0] == str(tmp_path / "numba")
    assert runs[0][2] >= 1                         # compiled (and written) the first time
    assert runs[1][1] >= 1 and runs[1][2] == 0     # loaded from the cache the second time
    assert any(name.endswith(".nbi") for _, _, files in os.walk(tmp_path) for name in files)


def _boundary_cages():
    yield from _cages()
    p, f = open_grid()
    for mode in ("none", "edge-and-corner"):
        yield mode, Cage(p, f, boundary=mode)
    yield "holes", Cage(CUBE_POINTS, CUBE_FACES, holes=[0])
    yield "chaikin", Cage(CUBE_POINTS, CUBE_FACES, sharpness={(0, 1): 2.5, (1, 3): 0.5},
                          crease_method="chaikin")


@pytest.mark.parametrize("limit", [False, True])
def test_catmull_clark_refine_applies_the_plans_matrices(limit):
    """``refine`` applies each level's rows as the kernel makes them (no matrices): the same
    points as the plan's level matrices, and as the composed stencil matrix (scipy) to 1e-12;
    the same faces and holes."""
    rng = np.random.default_rng(3)
    sub = make_subdivider("catmull-clark")
    for name, cage in _boundary_cages():
        cage = cage.with_points(cage.points + 0.1 * rng.standard_normal(cage.points.shape))
        out = sub.refine(cage, 3, limit=limit)
        plan = sub.plan(cage, 3, limit=limit)
        pos, normals = plan.apply(cage.points)
        scale = np.abs(cage.points).max()
        np.testing.assert_allclose(out.points, pos, rtol=0, atol=1e-12 * scale, err_msg=name)
        np.testing.assert_allclose(out.points, plan.matrix() @ cage.points, rtol=0,
                                   atol=1e-12 * scale, err_msg=name)
        if limit:
            np.testing.assert_allclose(out.normals, normals, rtol=0, atol=1e-12, err_msg=name)
        assert out.faces == plan.result.faces, name
        assert (out.face_holes == plan.result.face_holes).all(), name


def test_quad_split_edges_are_those_of_the_faces():
    """The edges, twins and half-edge edges a quad split makes by arithmetic are the ones a sort
    of the child's faces finds (``Topology.from_faces``), edge for edge."""
    from SubdivWorkbench.core.topology import Topology, refine_primal
    for name, cage in _boundary_cages():
        t = cage.topology
        for _ in range(2):
            child = refine_primal(t)
            ref = Topology.from_faces(child.n_vertices, child.face_offsets, child.face_indices)
            key = lambda ev: sorted(map(tuple, np.sort(ev, axis=1).tolist()))  # noqa: E731
            assert key(child.edge_vertices) == key(ref.edge_vertices), name
            assert (child.he_twin == ref.he_twin).all(), name
            ev = child.edge_vertices[child.he_edge]            # each half-edge's edge holds it
            pair = np.stack([child.face_indices, child.he_tip], axis=1)
            assert (np.sort(ev, axis=1) == np.sort(pair, axis=1)).all(), name
            assert (child.edge_he[child.he_edge, 0] == np.arange(child.n_halfedges))[
                child.he_twin < 0].all(), name
            t = child


@pytest.mark.parametrize("scheme", ["catmull-clark", "doo-sabin"])
def test_limit_operators_apply_their_matrices(scheme):
    """The CC and DS limit operators sum their rows straight from the rings (no matrices): the
    same limit points as their matrices (scipy) to 1e-12, normals as numpy's cross product."""
    rng = np.random.default_rng(5)
    sub = make_subdivider(scheme)
    for name, cage in _boundary_cages():
        last = sub.plan(cage, 2).result
        pts = rng.standard_normal((last.n_vertices, 3))
        op = sub.limit_operator(last)
        if not hasattr(op, "apply"):
            continue
        L, T1, T2 = op.matrices()
        pos, nrm = op.apply(pts)
        np.testing.assert_allclose(pos, L @ pts, rtol=0, atol=1e-12, err_msg=name)
        assert op.apply(pts, normals=False)[1] is None
        n = np.cross(T1 @ pts, T2 @ pts)
        length = np.linalg.norm(n, axis=1, keepdims=True)
        ok = length[:, 0] > 1e-9
        np.testing.assert_allclose(nrm[ok], (n / np.where(length > 0, length, 1))[ok], rtol=0,
                                   atol=1e-10, err_msg=name)


@pytest.mark.parametrize("scale", [1e-300, 1e-70, 1e-50, 1.0, 1e50, 1e70, 1e300])
def test_unit_normals_are_numpys_at_any_scale(scale):
    """``unit_normals`` (both of ``_unit_cross``'s branches: direct inside float64's comfortable
    range, rescaled outside it) = numpy's cross product of the vectors scaled to 1."""
    from SubdivWorkbench.core.stencils import unit_normals
    rng = np.random.default_rng(11)
    t1, t2 = rng.standard_normal((2, 200, 3))
    ref = np.cross(t1, t2)
    ref /= np.linalg.norm(ref, axis=1, keepdims=True)
    np.testing.assert_allclose(unit_normals(t1 * scale, t2 * scale), ref, rtol=0, atol=1e-13)
    np.testing.assert_allclose(unit_normals(t1 * scale, t2), ref, rtol=0, atol=1e-13)


def test_closed_smooth_limit_from_the_parent_level_is_the_rings():
    """A closed level with nothing sharp takes its limit rows from the parent's rings and edges
    (no rings of its own): the same points and normals as the ring kernel, and as its matrices
    (scipy) to 1e-12."""
    from SubdivWorkbench.core.schemes.catmull_clark import QuadLimit
    rng = np.random.default_rng(8)
    p, f = mixed_cage()
    for cage in (Cage(CUBE_POINTS, CUBE_FACES), Cage(p, f)):
        last = make_subdivider("catmull-clark").plan(cage, 3).result
        pts = rng.standard_normal((last.n_vertices, 3))
        op = QuadLimit(last, None, None)
        assert op._parent is not None and "rings" not in last.topology._cache
        pos, nrm = op.apply(pts)
        ring_op = QuadLimit(last, None, None)
        ring_op._parent = None                      # the rings of the level itself
        pos_r, nrm_r = ring_op.apply(pts)
        np.testing.assert_allclose(pos, pos_r, rtol=0, atol=1e-13)
        np.testing.assert_allclose(nrm, nrm_r, rtol=0, atol=1e-13)
        L, T1, T2 = op.matrices()
        np.testing.assert_allclose(pos, L @ pts, rtol=0, atol=1e-12)
        n = np.cross(T1 @ pts, T2 @ pts)
        np.testing.assert_allclose(nrm, n / np.linalg.norm(n, axis=1, keepdims=True), rtol=0,
                                   atol=1e-10)
