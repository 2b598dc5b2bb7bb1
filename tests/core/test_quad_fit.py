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
