"""Loop B-rep faces (core/loop_patches.py) against independent references: linear precision of
Loop on a flat regular grid (the barycentric table), exact polynomial data (the least-squares
operators), and the core's limit points one level deeper than the fit ever looked."""

import os

import numpy as np
import pytest

from SubdivWorkbench.core import Cage, CageError, io, subdivide
from SubdivWorkbench.core import loop_patches as lp
from tests.core.shapes import tri_grid

EXAMPLES = os.path.join(os.path.dirname(__file__), "..", "..", "examples")


def test_bary_table_follows_the_refinement():
    """A flat regular grid: Loop reproduces linear functions, so the refined point at
    barycentric (N-i-j, i, j)/N of an interior triangle is that affine combination."""
    pts, faces = tri_grid(9, 9)
    cage = Cage(pts, faces)
    level, N = 3, 8
    fine = subdivide(cage, "loop", level)
    G = lp.bary_table(cage.n_faces, level, fine.face_indices)
    fi = cage.face_indices.reshape(-1, 3)
    i, j = np.meshgrid(np.arange(N + 1), np.arange(N + 1), indexing="ij")
    inside = i + j <= N
    assert (G[:, inside] >= 0).all() and (G[:, ~inside] == -1).all()
    b = np.stack([N - i[inside] - j[inside], i[inside], j[inside]], -1) / N
    for f in (40, 41, 60, 77):              # interior triangles
        np.testing.assert_allclose(fine.points[G[f][inside]], b @ pts[fi[f]], atol=1e-12)
    # every refined vertex is somewhere in the table
    assert set(np.unique(G[G >= 0])) == set(range(fine.n_vertices))


@pytest.mark.parametrize("r", [0, 1, 2])
def test_operators_reproduce_polynomials(r):
    """Data that is a cubic polynomial in barycentric coordinates is bilinear-cubic in each
    quad's parameters: the joint fit reproduces it at points it was not fitted at, up to the bias
    of the small second-difference penalty (~1e-6 of the data here)."""
    N, nf = max(16, 8 << r), 2     # as fit_loop: 8 n points per cage edge, 16 at least
    Nc = 2 * N
    Gc = np.arange(nf * (Nc + 1) ** 2).reshape(nf, Nc + 1, Nc + 1)
    i, j = np.meshgrid(np.arange(Nc + 1), np.arange(Nc + 1), indexing="ij")
    b1, b2 = (i / Nc).ravel(), (j / Nc).ravel()
    P = np.zeros((Gc.size, 3))
    for f in range(nf):
        P[Gc[f].ravel()] = np.stack([b1, b2, (f + 1) * b1 * b2 + b1 ** 3 - 2 * b2 ** 2], -1)
    nb = np.full((nf, 3), -1)
    groups = lp.fit_triangles(P, Gc[:, ::2, ::2], np.full(nf, r), N, nb, np.ones((nf, 3)))
    res, (l1, l2) = lp._evaluate_groups(groups, Nc)
    for tris, X, _ in res:
        for k in range(3):
            gi, gj = lp._global_index(k, l1, l2, Nc)
            assert np.abs(X[:, k] - P[Gc[tris][:, gi, gj]]).max() < 1e-5


def _independent_errors(cage, fs, level):
    """Largest distance and normal angle of the fitted faces against the core's limit at
    ``level`` (deeper than the fit's own check), evaluated per face with scipy's basis."""
    fine = subdivide(cage, "loop", level, limit=True)
    Nc = 1 << level
    G = lp.bary_table(cage.n_faces, level, fine.face_indices)
    l1, l2, s0, t0 = lp.quad_samples(Nc)
    alphas = lp.corner_exponents(cage)[cage.face_indices.reshape(-1, 3)]
    dev, ang = 0.0, 0.0
    for p in fs.patches:
        s, t = lp.reparam(s0, t0, alphas[p.triangle, p.corner])
        gi, gj = lp._global_index(p.corner, l1, l2, Nc)
        vid = G[p.triangle, gi, gj]
        X = p.evaluate(s, t)
        n = np.cross(p.evaluate(s, t, 1, 0), p.evaluate(s, t, 0, 1))
        dev = max(dev, np.linalg.norm(X - fine.points[vid], axis=1).max())
        ang = max(ang, lp._angle(n, fine.normals[vid]).max())
    return dev, ang


def test_fit_on_a_regular_grid_is_within_tolerance():
    # the four grid corners pinned: unpinned, the boundary runs smoothly through them (an
    # irregular boundary vertex, like an extraordinary one)
    pts, faces = tri_grid(7, 7, lambda i, j: 0.08 * i * i + 0.05 * i * j - 0.03 * j * j)
    corners = {0: np.inf, 6: np.inf, 42: np.inf, 48: np.inf}
    cage = Cage(pts, faces, corner_sharpness=corners)
    tol = 1e-4 * cage.bounding_size()
    fs = lp.fit_loop(cage, tol, 0.5, max_level=1)
    rep = fs.report
    assert len(fs.patches) == 3 * cage.n_faces
    assert rep.within, (rep.max_dev, rep.max_angle, rep.max_g1)
    dev, ang = _independent_errors(cage, fs, rep.check_level + 1)
    assert dev <= 2 * tol and ang <= 1.0
    assert dev <= 2 * rep.max_dev + 1e-12


def test_reported_figures_are_those_measured_independently():
    cage = io.read(os.path.join(EXAMPLES, "tri_blob.obj"))
    fs = lp.fit_loop(cage, max_level=1)
    rep = fs.report
    dev, ang = _independent_errors(cage, fs, rep.check_level + 1)
    assert dev <= 1.5 * rep.max_dev and rep.max_dev <= 1.5 * dev
    assert ang <= 1.5 * rep.max_angle + 0.01


def test_a_wrong_face_is_caught():
    pts, faces = tri_grid(5, 5, lambda i, j: 0.1 * i * j)
    cage = Cage(pts, faces)
    fs = lp.fit_loop(cage, max_level=0)
    fs.patches[7].poles[2, 2] += 1e-3
    dev, _ = _independent_errors(cage, fs, fs.report.check_level)
    assert dev > 1e-4


def test_shared_edges_are_the_same_curve():
    """Neighbouring faces evaluate to the same points along their shared edges (C0)."""
    cage = io.read(os.path.join(EXAMPLES, "tri_blob.obj"))
    fs = lp.fit_loop(cage, max_level=1)
    w = np.linspace(0, 1, 11)
    ends = []
    for p in fs.patches:
        for u, v in ((w, 0 * w), (1 + 0 * w, w), (w, 1 + 0 * w), (0 * w, w)):
            ends.append(p.evaluate(u, v))
    pts = np.concatenate(ends)
    from scipy.spatial import cKDTree
    d, _ = cKDTree(pts).query(pts, k=2)
    # every boundary point of a face has a partner on another face (closed surface)
    assert d[:, 1].max() < 1e-9 * cage.bounding_size()


def test_non_triangle_cage_is_refused():
    cage = io.read(os.path.join(EXAMPLES, "cube.obj"))
    with pytest.raises(CageError, match="triangles"):
        lp.fit_loop(cage)
