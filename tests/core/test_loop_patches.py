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


def _surface_errors(cage, fs, level=8, away=0.02):
    """Independent of the fit's parameterisation: every face sampled on a 9 x 9 parameter grid
    (scipy's B-spline basis), each point against the core's limit ``level`` levels down: the
    distance to the tangent plane of the nearest limit point (the limit's spacing there is ~1e-3
    of the size; the plane is good to ~1e-6), and the angle to its normal for points farther than
    ``away`` (of the size) from the extraordinary vertices (nearer, the limit normal of Loop
    varies like a root of the distance and the nearest point's is no reference)."""
    from scipy.interpolate import BSpline
    from scipy.spatial import cKDTree
    deep = subdivide(cage, "loop", level, limit=True)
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
    dev = np.abs(np.einsum("ij,ij->i", X - deep.points[i], n)).max()
    ev = deep.points[:cage.n_vertices][np.asarray(cage.valence) != 6]
    far = cKDTree(ev).query(X)[0] > away * cage.bounding_size() if len(ev) else \
        np.ones(len(X), dtype=bool)
    return dev, lp._angle(N[far], n[far]).max()


def test_graded_corners_bring_a_blob_within_the_default_tolerances():
    """tri_blob has valence-3 and valence-5 vertices (the Loop limit's normal varies like the
    square root of the distance at valence 3): with the graded corner regions the fit is within
    1e-4 of the size and 0.5 deg, measured independently on the faces."""
    cage = io.read(os.path.join(EXAMPLES, "tri_blob.obj"))
    fs = lp.fit_loop(cage, max_level=2)
    rep = fs.report
    assert rep.within, (rep.max_dev, rep.max_angle, rep.max_g1, rep.extra)
    assert len(rep.extra["grade_counts"]) > 2          # refined at the vertices
    tol = 1e-4 * cage.bounding_size()
    dev, ang = _surface_errors(cage, fs)
    assert dev <= tol and dev <= 1.5 * rep.max_dev
    assert ang <= 0.5 + 0.1


def test_without_grading_the_blob_is_not_within():
    """The same fit with the grading switched off is several degrees off (the reference the
    grading is needed for), measured the same way."""
    cage = io.read(os.path.join(EXAMPLES, "tri_blob.obj"))
    fs = lp.fit_loop(cage, max_level=2, max_grade=0)
    assert not fs.report.within
    assert all(p.grade == 0 for p in fs.patches) and len(fs.patches) == 3 * cage.n_faces
    _, ang = _surface_errors(cage, fs, away=0.05)
    assert ang > 2.0


def test_a_wrong_face_is_caught():
    pts, faces = tri_grid(5, 5, lambda i, j: 0.1 * i * j)
    cage = Cage(pts, faces)
    fs = lp.fit_loop(cage, max_level=0)
    fs.patches[7].poles[2, 2] += 1e-3
    dev, _ = _independent_errors(cage, fs, fs.report.check_level)
    assert dev > 1e-4


def test_shared_edges_are_the_same_curve():
    """Neighbouring faces evaluate to the same points along their shared edges (C0), also where a
    coarse face meets two faces of the next grade (a T-junction: the fine faces' sides are the
    halves of the coarse one's, so each side sampled at k/64 lies on the sides sampled at
    k/128 of the others)."""
    from scipy.spatial import cKDTree
    cage = io.read(os.path.join(EXAMPLES, "tri_blob.obj"))
    fs = lp.fit_loop(cage, max_level=1, max_grade=2)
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
    other = ref_owner[idx] != q_owner[:, None]
    nearest = np.where(other, d, np.inf).min(axis=1)
    # every side point of a face lies on a side of another face (closed surface)
    assert nearest.max() < 1e-9 * cage.bounding_size()


def test_non_triangle_cage_is_refused():
    cage = io.read(os.path.join(EXAMPLES, "cube.obj"))
    with pytest.raises(CageError, match="triangles"):
        lp.fit_loop(cage)
