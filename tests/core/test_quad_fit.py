"""Fitted quad faces (core/quad_fit.py) against the core's limit points: a regular cage (the
limit is a bicubic B-spline, which the fit must reproduce) and the quad table's ordering."""

import os

import numpy as np

from SubdivWorkbench.core import Cage, io, subdivide
from SubdivWorkbench.core import quad_fit as qf

EXAMPLES = os.path.join(os.path.dirname(__file__), "..", "..", "examples")


def test_quad_table_follows_the_refinement():
    """A flat regular quad grid: Catmull-Clark reproduces linear functions, so the refined point
    at (i, j) / N of an interior face is the bilinear point of its corners."""
    n = 6
    i, j = np.meshgrid(np.arange(n, dtype=float), np.arange(n, dtype=float), indexing="ij")
    pts = np.stack([i, j, 0 * i], -1).reshape(-1, 3)
    v = (np.arange(n - 1)[:, None] * n + np.arange(n - 1)[None, :]).ravel()
    faces = np.stack([v, v + n, v + n + 1, v + 1], 1)
    cage = Cage(pts, faces.tolist())
    level, N = 3, 8
    fine = subdivide(cage, "catmull-clark", level)
    G = qf.quad_table(cage.n_faces, level, fine.face_indices)
    assert (G >= 0).all() and len(np.unique(G)) == fine.n_vertices
    f = 12                                       # an interior face
    c = pts[faces[f]]
    a, b = np.meshgrid(np.arange(N + 1) / N, np.arange(N + 1) / N, indexing="ij")
    bil = ((1 - a) * (1 - b))[..., None] * c[0] + (a * (1 - b))[..., None] * c[1] + \
        (a * b)[..., None] * c[2] + ((1 - a) * b)[..., None] * c[3]
    np.testing.assert_allclose(fine.points[G[f]], bil, atol=1e-12)


def test_regular_cage_is_reproduced():
    cage = io.read(os.path.join(EXAMPLES, "torus.obj"))          # all valence 4
    fs = qf.fit_quads(cage, "catmull-clark")
    assert fs.report.within
    assert fs.report.max_dev < 1e-8 * cage.bounding_size()
    assert fs.report.max_g1 < 1e-5


def _cube_with_unequal_knots(seed=3):
    q = io.read(os.path.join(EXAMPLES, "cube.obj"))
    rng = np.random.default_rng(seed)
    knots = {(int(a), int(b)): float(rng.uniform(0.5, 2)) for a, b in q.edges.tolist()}
    o = q.face_offsets
    faces = [q.face_indices[o[i]:o[i + 1]].tolist() for i in range(q.n_faces)]
    return Cage(q.points, faces, knots=knots)


def _surface_errors(cage, fs, level=8):
    """Every face on a 9 x 9 parameter grid (scipy's basis) against the core's NURSS limit
    ``level`` levels down: distance to the tangent plane of the nearest limit point, and the
    angle to its normal (independent of the fit's sampling and parameterisation)."""
    from scipy.interpolate import BSpline
    from scipy.spatial import cKDTree
    deep = subdivide(cage, "nurss-cubic", level, limit=True)
    w = np.linspace(0, 1, 9)
    X, N = [], []
    for p in fs.patches:
        b = BSpline(p.uknots, np.eye(len(p.uknots) - 4), 3)
        B, dB = b(w), b.derivative()(w)
        X.append(np.einsum("ia,abc,jb->ijc", B, p.poles, B).reshape(-1, 3))
        N.append(np.cross(np.einsum("ia,abc,jb->ijc", dB, p.poles, B),
                          np.einsum("ia,abc,jb->ijc", B, p.poles, dB)).reshape(-1, 3))
    X, N = np.concatenate(X), np.concatenate(N)
    _, i = cKDTree(deep.points).query(X)
    n = deep.normals[i] / np.linalg.norm(deep.normals[i], axis=1)[:, None]
    from SubdivWorkbench.core.loop_patches import _angle
    return np.abs(np.einsum("ij,ij->i", X - deep.points[i], n)).max(), _angle(N, n).max()


def test_unequal_intervals_at_extraordinary_vertices_are_graded_within_tolerance():
    """Unequal knot intervals around the cube's valence-3 corners: no exact patches, and one fit
    level is ~1e-3 of the size and degrees off near the corners; the graded regions bring it
    within 1e-4 of the size and 0.5 deg, measured on the faces independently."""
    cage = _cube_with_unequal_knots()
    tol = 1e-4 * cage.bounding_size()
    flat = qf.fit_quads(cage, "nurss-cubic", tol, 0.5, max_grade=0)
    assert not flat.report.within
    fs = qf.fit_quads(cage, "nurss-cubic", tol, 0.5)
    assert fs.report.within, (fs.report.max_dev, fs.report.max_angle, fs.report.max_g1)
    assert len(fs.report.extra["grade_counts"]) > 2
    dev, ang = _surface_errors(cage, fs)
    assert dev <= tol and ang <= 0.5 + 0.1
    dev0, ang0 = _surface_errors(cage, flat)
    assert dev0 > 3 * tol or ang0 > 1.0


def test_graded_sides_are_the_same_curve():
    """C0 also at the T-junctions of the graded regions: every side point of a face (sampled at
    k/64) lies on a side of another face (sampled at k/128)."""
    from scipy.spatial import cKDTree
    cage = _cube_with_unequal_knots()
    fs = qf.fit_quads(cage, "nurss-cubic", None, 0.5, max_grade=2)
    assert max(p.grade for p in fs.patches) == 2

    def sides(w):
        out, owner = [], []
        for i, p in enumerate(fs.patches):
            for u, v in ((w, 0 * w), (1 + 0 * w, w), (w, 1 + 0 * w), (0 * w, w)):
                out.append(p.evaluate(u, v))
                owner.append(np.full(len(w), i))
        return np.concatenate(out), np.concatenate(owner)

    ref, ref_owner = sides(np.linspace(0, 1, 129))
    q, q_owner = sides(np.linspace(0, 1, 65))
    d, idx = cKDTree(ref).query(q, k=6)
    nearest = np.where(ref_owner[idx] != q_owner[:, None], d, np.inf).min(axis=1)
    assert nearest.max() < 1e-9 * cage.bounding_size()


def test_grading_stops_at_its_budget_and_says_so(monkeypatch):
    """A grading the budget does not allow (here: none beyond the first level) keeps every face of
    the last level it made: a closed set of faces, reported not within."""
    from scipy.spatial import cKDTree
    cage = _cube_with_unequal_knots()
    fs = qf.fit_quads(cage, "nurss-cubic", None, 0.5)
    from SubdivWorkbench.core import loop_patches
    monkeypatch.setattr(loop_patches, "GRADE_BUDGET", 1.0)
    cut = qf.fit_quads(cage, "nurss-cubic", None, 0.5)
    assert fs.report.within and not cut.report.within
    assert len(cut.patches) == 24 and cut.report.extra["grade_counts"] == [24]
    w = np.linspace(0, 1, 17)
    pts = np.concatenate([p.evaluate(u, v) for p in cut.patches
                          for u, v in ((w, 0 * w), (1 + 0 * w, w), (w, 1 + 0 * w), (0 * w, w))])
    d, _ = cKDTree(pts).query(pts, k=2)
    assert d[:, 1].max() < 1e-9 * cage.bounding_size()
