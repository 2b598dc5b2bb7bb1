"""Limit points are where refinement converges; limit normals agree with finite differences."""

import numpy as np
import pytest

from SubdivWorkbench.core import Cage, make_subdivider, subdivide

from .shapes import CUBE_FACES, CUBE_POINTS, mixed_cage, open_grid

INF = float("inf")


def star_matrix(cage, v):
    """Catmull-Clark's local subdivision matrix of the star of vertex ``v`` (all-quad cage).

    The star (v, its spoke neighbours, the faces around it) is invariant: the child star depends
    only on it. The matrix comes from one level of refinement of the star alone, so powering it is
    deep refinement of v's neighbourhood."""
    faces = [f for f in cage.faces if v in f]
    verts = sorted({u for f in faces for u in f}, key=lambda u: (u != v, u))
    local = {u: k for k, u in enumerate(verts)}
    sharp = {(local[a], local[b]): s for (a, b), s in cage.sharpness.items()
             if a in local and b in local and v in (a, b)}
    star = Cage(cage.points[verts], [tuple(local[u] for u in f) for f in faces],
                sharpness=sharp, corner_sharpness={0: cage.vertex_sharpness[v]},
                boundary=cage.boundary)
    S = make_subdivider("catmull-clark").stencils(star, 1).toarray()
    # rows of the child star: v, the edge points of v's spokes, the face points
    spokes = [e for e, (a, b) in enumerate(star.edges.tolist()) if 0 in (a, b)]
    others = [int(star.edges[e].sum()) for e in spokes]          # the other end of each spoke
    nv, ne = star.n_vertices, star.n_edges
    rows = [0] + [nv + e for e in spokes] + [nv + ne + f for f in range(star.n_faces)]
    # columns in the same roles: v, spoke ends, the vertex opposite v in each face
    diag = [f[(f.index(0) + 2) % 4] for f in star.faces]
    cols = [0] + others + diag
    M = S[np.ix_(rows, cols)]
    return M, [verts[c] for c in cols], star


def deep_limit(cage, v, steps=60):
    M, order, _ = star_matrix(cage, v)
    # invariance: the child star's points depend only on the star's points
    assert np.allclose(M.sum(axis=1), 1.0)
    p = cage.points[order]
    return (np.linalg.matrix_power(M, steps) @ p)[0]


@pytest.mark.parametrize("sharp", [False, True])
def test_limit_points_are_where_refinement_converges(sharp):
    pts, faces = mixed_cage()
    kw = {"sharpness": {(5, 6): INF, (6, 7): INF}} if sharp else {}
    c1 = subdivide(Cage(pts, faces, **kw), "catmull-clark", 1)          # all quads
    lim = make_subdivider("catmull-clark").refine(c1, 0, limit=True).points
    size = c1.bounding_size()
    for v in range(c1.n_vertices):
        assert np.linalg.norm(deep_limit(c1, v) - lim[v]) <= 1e-9 * size, v


def test_boundary_and_corner_limits_converge():
    pts, faces = open_grid(5, 4, seed=3)
    for mode in ("edge-only", "edge-and-corner"):
        c = Cage(pts, faces, boundary=mode)
        lim = make_subdivider("catmull-clark").refine(c, 0, limit=True).points
        for v in range(c.n_vertices):
            assert np.linalg.norm(deep_limit(c, v) - lim[v]) < 1e-9, (mode, v)


def test_deep_refinement_converges_globally():
    """The first n vertices keep their ids: after 6 more levels they approach the limit."""
    c = Cage(CUBE_POINTS, CUBE_FACES)
    c1 = subdivide(c, "catmull-clark", 1)
    lim = make_subdivider("catmull-clark").refine(c1, 0, limit=True).points
    errs = [np.abs(subdivide(c1, "catmull-clark", k).points[:c1.n_vertices] - lim).max()
            for k in (2, 4, 6)]
    assert errs[2] < errs[1] < errs[0]
    assert errs[2] < 1e-3


def fd_normals(out):
    """Finite-difference normals: area-weighted normals of the limit mesh's faces at each vertex."""
    p = out.points
    tri = out.triangles()
    n = np.cross(p[tri[:, 1]] - p[tri[:, 0]], p[tri[:, 2]] - p[tri[:, 0]])
    acc = np.zeros_like(p)
    for k in range(3):
        np.add.at(acc, tri[:, k], n)
    return acc / np.linalg.norm(acc, axis=1, keepdims=True)


def angle_deg(a, b):
    return np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", a, b), -1, 1)))


@pytest.mark.parametrize("scheme", ["catmull-clark", "doo-sabin"])
@pytest.mark.parametrize("which", ["closed", "open"])
def test_normals_agree_with_finite_differences(scheme, which):
    pts, faces = mixed_cage() if which == "closed" else open_grid(6, 5, seed=1)
    c = Cage(pts, faces)
    worst = []
    for level in (3, 4, 5):
        out = subdivide(c, scheme, level, limit=True)
        t = out.topology
        # boundary vertices with one face are left to test_one_face_corner_normals: there the
        # surface approaches its tangent plane only like k 4^-k (a Jordan block), too slowly
        # for finite differences
        bd = t.boundary_vertex_mask & (t.vertex_face_count > 1)
        keep = ~(t.boundary_vertex_mask & (t.vertex_face_count == 1))
        a = np.where(keep, angle_deg(out.normals, fd_normals(out)), 0.0)
        worst.append((a[~bd].max(), a[bd].max() if bd.any() else 0.0))
    # finite differences are O(h): the worst angle falls about by half per level
    interior = [w[0] for w in worst]
    assert interior[2] < 1.5 and interior[2] < 0.6 * interior[0]
    if which == "open":
        boundary = [w[1] for w in worst]
        assert boundary[2] < 2.0 and boundary[2] < 0.6 * boundary[0]


def test_crease_normals_lie_between_the_two_sides():
    pts, faces = open_grid(7, 6, seed=2)
    pts[:, 2] += 1.5 * np.abs(pts[:, 0] - 3.0)          # a V-shaped valley along x = 3
    n = 6
    crease = {(3 * n + j, 3 * n + j + 1): INF for j in range(n - 1)}
    c = Cage(pts, faces, sharpness=crease)
    out = subdivide(c, "catmull-clark", 4, limit=True)
    fd = fd_normals(out)
    a = angle_deg(out.normals, fd)
    assert np.nanmax(a[~out.topology.boundary_vertex_mask]) < 3.0


def test_dart_normals_and_positions():
    """A crease that stops inside the surface ends in a dart: exact position, smooth normal."""
    pts, faces = open_grid(8, 8, seed=4)
    n = 8
    crease = {(i * n + 4, (i + 1) * n + 4): INF for i in range(1, 4)}     # ends at (4, 4)
    c1 = subdivide(Cage(pts, faces, sharpness=crease), "catmull-clark", 1)
    lim = make_subdivider("catmull-clark").refine(c1, 0, limit=True)
    dart = 4 * n + 4
    assert np.linalg.norm(deep_limit(c1, dart) - lim.points[dart]) < 1e-9
    out = subdivide(Cage(pts, faces, sharpness=crease), "catmull-clark", 4, limit=True)
    assert np.allclose(np.linalg.norm(out.normals, axis=1), 1.0)
    a = angle_deg(out.normals, fd_normals(out))
    assert a[dart] < 3.0


def test_one_face_corner_normals():
    """At a boundary vertex with one face the tangent plane is spanned by the boundary tangent
    and the direction the refined points approach from once the limit (eigenvalue 1) and the
    boundary tangent (1/2) are taken out: found here by deep refinement of the star (power
    iteration of its local matrix with those two modes projected out, renormalised each step)."""
    pts, faces = open_grid(4, 4, seed=6)
    c = Cage(pts, faces)
    lim = make_subdivider("catmull-clark").refine(c, 0, limit=True)
    for v in np.flatnonzero(c.topology.vertex_face_count == 1):
        M, order, _ = star_matrix(c, v)
        wr, right = np.linalg.eig(M)
        wl, left = np.linalg.eig(M.T)
        proj = np.eye(len(M))
        for lam in (1.0, 0.5):
            r = np.real(right[:, np.argmin(np.abs(wr - lam))])
            l_ = np.real(left[:, np.argmin(np.abs(wl - lam))])
            proj -= np.outer(r, l_) / (l_ @ r)
        p = c.points[order]
        d = p.copy()
        for _ in range(3000):
            d = M @ (proj @ d)
            d /= np.abs(d).max()
        n = np.cross(p[1] - p[2], d[0])               # boundary tangent x approach direction
        n /= np.linalg.norm(n)
        assert abs(abs(n @ lim.normals[v]) - 1.0) < 1e-6, v


@pytest.mark.parametrize("scheme", ["catmull-clark", "doo-sabin", "loop", "nurss-cubic",
                                    "nurss-quadratic"])
def test_limit_at_level_zero_on_any_cage(scheme):
    """Level 0 with limit=True: the cage's own vertices on the limit surface, the same points as
    a level-1 limit gives for the vertices it keeps (primal schemes) or a finite result."""
    if scheme == "loop":
        pts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
        faces = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
    else:
        pts, faces = mixed_cage()
    c = Cage(pts, faces)
    out0 = make_subdivider(scheme).refine(c, 0, limit=True)
    assert out0.n_vertices == c.n_vertices
    assert np.isfinite(out0.points).all() and np.isfinite(out0.normals).all()
    if scheme in ("catmull-clark", "loop", "nurss-cubic"):
        out1 = make_subdivider(scheme).refine(c, 1, limit=True)
        assert np.abs(out1.points[:c.n_vertices] - out0.points).max() < 1e-9
