"""Loop subdivision (SPEC §7): box-spline refinement on regular grids, limit points and normals,
B-spline boundaries and creases, counts, symmetry, affine invariance, bad input, boundary modes.

The references here are written independently of the package: the three-direction quartic box
spline by its own refinement mask (a product of 1-D factors), its values at the integers from the
refinement equation, the 1-ring subdivision matrices from the rules of SPEC §7, and the closed
cubic B-spline of ``refs.periodic_cubic``.
"""

import warnings

import numpy as np
import pytest
from scipy.signal import convolve2d
from scipy.spatial import cKDTree

from SubdivWorkbench.core import Cage, CageError, available_schemes, make_subdivider
from SubdivWorkbench.core import set_output_limit
from SubdivWorkbench.core.schemes.base import OUTPUT_LIMIT
from SubdivWorkbench.core.topology import Topology

from .refs import periodic_cubic

INF = float("inf")
LOOP = make_subdivider("loop")      # first: the registry loads every scheme module only when empty

from SubdivWorkbench.core.schemes.loop import refine_loop, visible_faces  # noqa: E402


# ---- cages ---------------------------------------------------------------------------------
def icosahedron(noise=0.0, seed=0):
    p = (1 + 5 ** 0.5) / 2
    pts = np.array([[-1, p, 0], [1, p, 0], [-1, -p, 0], [1, -p, 0], [0, -1, p], [0, 1, p],
                    [0, -1, -p], [0, 1, -p], [p, 0, -1], [p, 0, 1], [-p, 0, -1], [-p, 0, 1]], float)
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
             (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
             (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    pts = pts + noise * np.random.default_rng(seed).standard_normal(pts.shape)
    return pts, faces


def octahedron():
    pts = np.array([[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], float)
    faces = [(0, 1, 4), (1, 2, 4), (2, 3, 4), (3, 0, 4), (1, 0, 5), (2, 1, 5), (3, 2, 5), (0, 3, 5)]
    return pts, faces


def tri_grid(m, n, periodic=False, seed=1, planar=False):
    """Vertices (i, j) -> i*n + j; triangles (i,j),(i+1,j),(i+1,j+1) and (i,j),(i+1,j+1),(i,j+1)
    (edge directions (1,0), (0,1), (1,1)); a torus when ``periodic``."""
    rng = np.random.default_rng(seed)
    i, j = np.meshgrid(np.arange(m, dtype=float), np.arange(n, dtype=float), indexing="ij")
    z = np.zeros_like(i) if planar else 0.4 * rng.standard_normal(i.shape)
    pts = np.stack([i + 0.2 * rng.standard_normal(i.shape), j + 0.2 * rng.standard_normal(i.shape),
                    z], -1).reshape(-1, 3)
    if periodic:
        pts = rng.standard_normal((m * n, 3))

    def idx(a, b):
        return (a % m) * n + (b % n)

    last_a, last_b = (m, n) if periodic else (m - 1, n - 1)
    faces = []
    for a in range(last_a):
        for b in range(last_b):
            faces += [(idx(a, b), idx(a + 1, b), idx(a + 1, b + 1)),
                      (idx(a, b), idx(a + 1, b + 1), idx(a, b + 1))]
    return pts, faces


def fan(n, seed=2, planar=False):
    """A disk: centre 0 of valence n and rim 1..n."""
    rng = np.random.default_rng(seed)
    ang = 2 * np.pi * (np.arange(n) + 0.3 * rng.random(n)) / n
    rim = np.stack([np.cos(ang), np.sin(ang), np.zeros(n) if planar else
                    0.3 * rng.standard_normal(n)], 1)
    pts = np.vstack([[0, 0, 0 if planar else 0.5], rim])
    faces = [(0, 1 + k, 1 + (k + 1) % n) for k in range(n)]
    return pts, faces


# ---- independent references ----------------------------------------------------------------
def box_mask():
    """Refinement mask of the three-direction quartic box spline (directions (1,0), (0,1), (1,1),
    each twice): the coefficients of (1+x)^2 (1+y)^2 (1+xy)^2 / 16, centred (5 x 5)."""
    mask = np.ones((1, 1))
    for k in (np.array([[1, 1]]).T, np.array([[1, 1]]), np.eye(2)):
        mask = convolve2d(convolve2d(mask, k), k)
    return mask / 16.0


def box_refine_periodic(P):
    """One box-spline refinement of a periodic control net P (N, M, 3): upsample, convolve."""
    N, M = P.shape[:2]
    U = np.zeros((2 * N, 2 * M, 3))
    U[::2, ::2] = P
    a = box_mask()
    out = np.zeros_like(U)
    for di in range(-2, 3):
        for dj in range(-2, 3):
            if a[di + 2, dj + 2]:
                out += a[di + 2, dj + 2] * np.roll(U, (di, dj), axis=(0, 1))
    return out


def box_values_at_integers():
    """phi(k), k in [-2, 2]^2, of the box spline: the solution of the refinement equation
    phi(m) = sum_j a(2m - j) phi(j) summing to 1."""
    a = box_mask()
    r = np.arange(-3, 4)
    K = [(x, y) for x in r for y in r]
    T = np.zeros((len(K), len(K)))
    for p, (mx, my) in enumerate(K):
        for q, (jx, jy) in enumerate(K):
            dx, dy = 2 * mx - jx, 2 * my - jy
            if abs(dx) <= 2 and abs(dy) <= 2:
                T[p, q] = a[dx + 2, dy + 2]
    w, V = np.linalg.eig(T)
    phi = np.real(V[:, np.argmin(np.abs(w - 1))])
    phi = phi / phi.sum()
    return {k: phi[i] for i, k in enumerate(K) if abs(phi[i]) > 1e-12}


def grid_coords(cage, levels, shape):
    """Grid position (in the level's doubled lattice) of every output vertex, level by level."""
    m, n = shape
    c = np.stack(np.meshgrid(np.arange(m), np.arange(n), indexing="ij"), -1).reshape(-1, 2)
    size = np.array([m, n])
    for k in range(levels):
        ev = LOOP.refine(cage, k).edges
        d = (c[ev[:, 1]] - c[ev[:, 0]] + 1) % size - 1          # -1, 0, 1 across the seam
        c = np.vstack([2 * c, (2 * c[ev[:, 0]] + d) % (2 * size)])
        size = 2 * size
    return c


def ring(faces, v):
    """Neighbours of an interior vertex v in counter-clockwise order (from the faces)."""
    nxt = {}
    for f in faces:
        if v in f:
            i = f.index(v)
            nxt[f[(i + 1) % 3]] = f[(i + 2) % 3]
    start = next(iter(nxt))
    out = [start]
    while nxt[out[-1]] != start:
        out.append(nxt[out[-1]])
    return out


def one_ring_matrix(n, sharp_spoke=None):
    """Loop's subdivision matrix of an interior 1-ring [V, P_0..P_{n-1}] (SPEC §7 rules); with a
    ``sharp_spoke`` (a dart) that spoke's edge point is the midpoint."""
    beta = (5 / 8 - (3 / 8 + np.cos(2 * np.pi / n) / 4) ** 2) / n
    M = np.zeros((n + 1, n + 1))
    M[0, 0], M[0, 1:] = 1 - n * beta, beta
    for k in range(n):
        if k == sharp_spoke:
            M[1 + k, [0, 1 + k]] = 0.5
            continue
        M[1 + k, [0, 1 + k]] = 3 / 8
        M[1 + k, 1 + (k - 1) % n] += 1 / 8
        M[1 + k, 1 + (k + 1) % n] += 1 / 8
    return M


# ---- tests ---------------------------------------------------------------------------------
def test_registered():
    assert "loop" in available_schemes()
    assert make_subdivider("Loop").name == "loop"


def test_euler_counts_closed_and_open():
    c = Cage(*icosahedron())
    for k in range(4):
        r = LOOP.refine(c, k)
        assert (r.n_vertices, r.n_edges, r.n_faces) == (10 * 4 ** k + 2, 30 * 4 ** k, 20 * 4 ** k)
        assert r.euler_characteristic == 2 and LOOP.estimate(c, k) == r.n_vertices
        assert (r.face_sizes == 3).all()
    g = Cage(*tri_grid(4, 5))
    prev = g
    for k in range(1, 4):
        r = LOOP.refine(g, k)
        assert r.n_vertices == prev.n_vertices + prev.n_edges == LOOP.estimate(g, k)
        assert r.n_faces == 4 * prev.n_faces and r.euler_characteristic == 1
        assert len(r.boundary_edges) == 2 * len(prev.boundary_edges) and r.genus() == 0
        prev = r


@pytest.mark.parametrize("make", [lambda: icosahedron(0.1), lambda: tri_grid(4, 5),
                                  lambda: tri_grid(4, 5, periodic=True)])
def test_arithmetic_topology_matches_a_sorted_build(make):
    """refine_loop's edges, twins, valences, boundary and edge ranks equal what a sorted build of
    the same faces gives."""
    t = Cage(*make()).topology
    for _ in range(3):
        child = refine_loop(t)
        ref = Topology.from_faces(child.n_vertices, child.face_offsets, child.face_indices)
        def key(ev, nv=child.n_vertices):
            return np.sort(np.sort(ev, axis=1).astype(np.int64) @ [nv, 1])

        assert child.n_edges == ref.n_edges
        assert np.array_equal(key(child.edge_vertices), key(ref.edge_vertices))
        assert np.array_equal(child.he_twin, ref.he_twin)
        assert np.array_equal(child.valence, ref.valence)
        assert np.array_equal(child.boundary_vertex_mask, ref.boundary_vertex_mask)
        ev = child.edge_vertices
        he = child.he_edge
        tip = child.face_indices[child.he_next]
        assert np.array_equal(np.sort(ev[he], axis=1), np.sort(np.stack(
            [child.face_indices, tip], 1), axis=1))
        assert np.array_equal(child.boundary_edge_mask, child.edge_he[:, 1] < 0)
        rank = child._cache["loop"]["rank"]
        slots = np.sort(ev.ravel().astype(np.int64) * 64 + rank.ravel())
        expect = np.sort(np.concatenate([v * 64 + np.arange(n) for v, n in
                                         enumerate(child.valence.tolist())]))
        assert np.array_equal(slots, expect)
        # ranks are counter-clockwise positions: in face (a, b, c) the spoke a-c follows a-b
        pos = {}
        for e, (u, w) in enumerate(ev.tolist()):
            pos[(u, w)], pos[(w, u)] = int(rank[e, 0]), int(rank[e, 1])
        bd = child.boundary_vertex_mask
        tri = child.face_indices.reshape(-1, 3).tolist()
        for f in tri:
            for a, b, c in ((f[0], f[1], f[2]), (f[1], f[2], f[0]), (f[2], f[0], f[1])):
                n = int(child.valence[a])
                nxt = pos[(a, b)] + 1
                assert pos[(a, c)] == (nxt if bd[a] else nxt % n)
        t = child


def test_regular_grid_is_box_spline_refinement():
    """On a periodic regular grid (every vertex of valence 6) three Loop levels equal three
    refinements of the quartic three-direction box spline."""
    m, n = 6, 7
    pts, faces = tri_grid(m, n, periodic=True)
    cage = Cage(pts, faces)
    for levels in (1, 2, 3):
        net = pts.reshape(m, n, 3)
        for _ in range(levels):
            net = box_refine_periodic(net)
        out = LOOP.refine(cage, levels)
        c = grid_coords(cage, levels, (m, n))
        err = np.abs(out.points - net[c[:, 0], c[:, 1]]).max()
        assert err < 1e-13, err


def test_big_grid_interior_is_box_spline_refinement():
    """Away from its boundary an open grid refines like the box spline too."""
    m, n, levels = 14, 13, 2
    pts, faces = tri_grid(m, n)
    cage = Cage(pts, faces)
    out = LOOP.refine(cage, levels)
    c = grid_coords(cage, levels, (m, n))
    net = pts.reshape(m, n, 3)
    ref = net
    for _ in range(levels):
        ref = box_refine_periodic(ref)          # wraps: compare far from the seam only
    s = 2 ** levels
    far = (c[:, 0] >= 5 * s) & (c[:, 0] <= (m - 6) * s) & (c[:, 1] >= 5 * s) & \
        (c[:, 1] <= (n - 6) * s)
    assert far.sum() > 50
    assert np.abs(out.points[far] - ref[c[far, 0], c[far, 1]]).max() < 1e-13


def test_regular_limit_points_are_box_spline_values():
    phi = box_values_at_integers()
    assert abs(phi[(0, 0)] - 0.5) < 1e-12 and abs(phi[(1, 1)] - 1 / 12) < 1e-12
    m, n = 6, 7
    pts, faces = tri_grid(m, n, periodic=True)
    P = pts.reshape(m, n, 3)
    ref = sum(w * np.roll(P, k, axis=(0, 1)) for k, w in phi.items()).reshape(-1, 3)
    lim = LOOP.refine(Cage(pts, faces), 0, limit=True)
    assert np.abs(lim.points - ref).max() < 1e-13


def test_limit_points_are_where_refinement_converges():
    """The limit mask equals the 1-ring subdivision matrix powered (deep refinement of the ring)
    at smooth vertices of valence 3 .. 9 and at darts."""
    cases = [icosahedron(0.15), octahedron()] + [fan(n) for n in range(3, 10)]
    checked = 0
    for pts, faces in cases:
        cage = Cage(pts, faces)
        lim = LOOP.refine(cage, 0, limit=True).points
        inner = [v for v in range(cage.n_vertices) if not cage.topology.boundary_vertex_mask[v]]
        for v in inner:
            r = ring(faces, v)
            M = np.linalg.matrix_power(one_ring_matrix(len(r)), 80)
            deep = (M @ pts[[v] + r])[0]
            assert np.linalg.norm(deep - lim[v]) < 1e-12
            checked += 1
    # a dart: one infinitely sharp spoke at the centre of a fan
    for n in (4, 5, 7):
        pts, faces = fan(n)
        cage = Cage(pts, faces, sharpness={(0, 1): INF})
        r = ring(faces, 0)
        k = r.index(1)
        M = np.linalg.matrix_power(one_ring_matrix(n, sharp_spoke=k), 120)
        deep = (M @ pts[[0] + r])[0]
        assert np.linalg.norm(deep - LOOP.refine(cage, 0, limit=True).points[0]) < 1e-12
        checked += 1
    assert checked > 20


def test_deep_refinement_converges_to_the_limit_of_every_level():
    """A crease triangle 0-1-7 and a semi-sharp edge (0, 5): once it has decayed (level 2), the
    limit masks of that level are where refinement converges, at about 1/4 per level."""
    pts, faces = icosahedron(0.1, seed=3)
    cage = Cage(pts, faces, sharpness={(0, 1): INF, (1, 7): INF, (7, 0): INF, (0, 5): 1.5})
    lim2 = LOOP.refine(cage, 2, limit=True).points
    errs = [np.linalg.norm(LOOP.refine(cage, k).points[:len(lim2)] - lim2, axis=1).max()
            for k in (5, 6, 7)]
    size = cage.bounding_size()
    assert errs[-1] < 2e-5 * size
    assert errs[1] < 0.3 * errs[0] and errs[2] < 0.3 * errs[1]


def test_limit_normals_match_finite_differences():
    pts, faces = icosahedron(0.12, seed=4)
    cage = Cage(pts, faces, sharpness={(3, 9): INF})
    lim = LOOP.refine(cage, 4, limit=True)
    t = lim.topology
    worst = 0.0
    for v in range(12):
        if t.boundary_vertex_mask[v] or v in (3, 9):
            continue
        r = ring([tuple(f) for f in lim.faces if v in f], v)
        d = lim.points[r] - lim.points[v]
        fd = np.cross(d, np.roll(d, -1, axis=0)).sum(axis=0)
        fd /= np.linalg.norm(fd)
        worst = max(worst, np.arccos(np.clip(fd @ lim.normals[v], -1, 1)))
    assert worst < 2e-2, worst


@pytest.mark.parametrize("boundary", ["edge-only", "edge-and-corner"])
def test_planar_cage_normals_point_up_everywhere(boundary):
    """Smooth, crease, boundary, dart and corner tangent masks all span the plane, oriented so
    that T1 x T2 points out of counter-clockwise faces."""
    pts, faces = tri_grid(5, 6, planar=True)
    sharp = {(7, 13): INF, (13, 19): INF, (8, 14): 0.5, (14, 15): 2.5}
    cage = Cage(pts, faces, sharpness=sharp, corner_sharpness={15: INF}, boundary=boundary)
    for levels in (0, 1, 2):
        out = LOOP.refine(cage, levels, limit=True)
        assert np.abs(out.normals - [0, 0, 1]).max() < 1e-12
        assert np.abs(out.points[:, 2]).max() < 1e-12
    f = fan(5, planar=True)
    out = LOOP.refine(Cage(*f, sharpness={(0, 2): INF}), 1, limit=True)
    assert np.abs(out.normals - [0, 0, 1]).max() < 1e-12


def test_boundary_is_the_cubic_bspline_of_the_boundary_polygon():
    m, n = 4, 5
    pts, faces = tri_grid(m, n)
    cage = Cage(pts, faces)
    loop = [(0, j) for j in range(n)] + [(i, n - 1) for i in range(1, m)] + \
        [(m - 1, j) for j in range(n - 2, -1, -1)] + [(i, 0) for i in range(m - 2, 0, -1)]
    poly = pts[[i * n + j for i, j in loop]]
    N = len(poly)
    levels = 3
    out = LOOP.refine(cage, levels)
    ref = periodic_cubic(poly, np.arange(N * 2 ** levels) / 2 ** levels)
    # refined boundary points sit on the spline's refined control polygon: compare limits
    lim = LOOP.refine(cage, levels, limit=True)
    bd = lim.topology.boundary_vertex_mask
    tree = cKDTree(ref)
    dist, _ = tree.query(lim.points[bd])
    assert bd.sum() == len(ref) and dist.max() < 1e-12
    assert out.n_vertices == lim.n_vertices


def test_interior_crease_loop_is_a_cubic_bspline():
    pts, faces = octahedron()
    pts = pts * [1.0, 1.3, 0.8]
    eq = [0, 1, 2, 3]
    sharp = {(eq[k], eq[(k + 1) % 4]): INF for k in range(4)}
    cage = Cage(pts, faces, sharpness=sharp)
    lim = LOOP.refine(cage, 3, limit=True)
    ref = periodic_cubic(pts[eq], np.arange(32) / 8)
    dist, _ = cKDTree(lim.points).query(ref)
    assert dist.max() < 1e-12


def test_corner_vertex_is_interpolated():
    pts, faces = icosahedron(0.1)
    cage = Cage(pts, faces, corner_sharpness={4: INF})
    for k in (1, 3):
        assert np.allclose(LOOP.refine(cage, k).points[4], pts[4], atol=1e-14)
    assert np.allclose(LOOP.refine(cage, 2, limit=True).points[4], pts[4], atol=1e-14)


def test_affine_invariance_and_stencils():
    pts, faces = tri_grid(4, 4)
    cage = Cage(pts, faces, sharpness={(5, 6): 1.3, (6, 10): INF}, corner_sharpness={9: 0.6},
                crease_method="chaikin")
    rng = np.random.default_rng(7)
    A = rng.standard_normal((3, 3)) + 3 * np.eye(3)
    b = rng.standard_normal(3)
    for levels in (1, 3):
        plan = LOOP.plan(cage, levels, limit=True)
        S = plan.matrix()
        assert np.abs(np.asarray(S.sum(axis=1)).ravel() - 1).max() < 1e-12
        out = LOOP.refine(cage, levels, limit=True)
        assert np.abs(S @ pts - out.points).max() < 1e-12
        moved = LOOP.refine(cage.with_points(pts @ A.T + b), levels, limit=True)
        assert np.abs(moved.points - (out.points @ A.T + b)).max() < 1e-11
        L, T1, T2 = plan.limit
        for T in (T1, T2):
            assert np.abs(np.asarray(T.sum(axis=1)).ravel()).max() < 1e-12
        assert np.abs(np.asarray(L.sum(axis=1)).ravel() - 1).max() < 1e-12


def test_relabelling_changes_nothing():
    pts, faces = icosahedron(0.2, seed=5)
    sharp = {(0, 1): INF, (1, 7): 1.5, (7, 0): 0.4}
    cage = Cage(pts, faces, sharpness=sharp, corner_sharpness={3: 2.0})
    rng = np.random.default_rng(6)
    perm = rng.permutation(len(pts))             # new index of old vertex i: perm[i]
    inv = np.argsort(perm)
    rot = [tuple(int(perm[f[(k + s) % 3]]) for k in range(3))
           for s, f in zip(rng.integers(0, 3, len(faces)), faces)]
    order = rng.permutation(len(rot))
    other = Cage(pts[inv], [rot[i] for i in order],
                 sharpness={(int(perm[a]), int(perm[b])): s for (a, b), s in sharp.items()},
                 corner_sharpness={int(perm[3]): 2.0})
    a = LOOP.refine(cage, 3, limit=True)
    b = LOOP.refine(other, 3, limit=True)
    dist, idx = cKDTree(b.points).query(a.points)
    assert dist.max() < 1e-12
    smooth = smooth_vertices(a)
    assert np.abs(a.normals[smooth] - b.normals[idx[smooth]]).max() < 1e-10


def test_mirror_symmetric_cage_gives_a_mirror_symmetric_surface():
    pts, faces = octahedron()
    pts = pts * [1.0, 1.4, 0.7]
    # mirror x -> -x swaps vertices 0 and 2; sharpness chosen symmetric
    sharp = {(0, 4): 1.5, (2, 4): 1.5, (1, 4): INF, (3, 5): 0.5}
    cage = Cage(pts, faces, sharpness=sharp, corner_sharpness={1: 0.7})
    out = LOOP.refine(cage, 3, limit=True)
    mirrored = out.points * [-1, 1, 1]
    dist, idx = cKDTree(out.points).query(mirrored)
    assert dist.max() < 1e-12
    smooth = smooth_vertices(out)
    assert smooth.sum() > 200
    assert np.abs(out.normals[idx[smooth]] - out.normals[smooth] * [-1, 1, 1]).max() < 1e-10


def smooth_vertices(out):
    """Vertices without sharp edges or sharpness (elsewhere the normal is one-sided, of the
    counter-clockwise span from the first sharp spoke, as in OpenSubdiv)."""
    sharp = np.zeros(out.n_vertices, dtype=bool)
    sharp[out.edges[out.edge_sharpness > 0].ravel()] = True
    return ~sharp & (out.vertex_sharpness == 0) & ~out.topology.boundary_vertex_mask


# ---- bad input (SPEC §9) for triangle cages ---------------------------------------------------
TRI = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [2, 0, 0]], float)


def test_non_triangle_cage_is_refused_with_a_hint():
    quad = Cage(TRI[:4], [(0, 1, 3, 2)])
    with pytest.raises(CageError, match="catmull-clark") as info:
        LOOP.refine(quad, 1)
    assert info.value.indices == [0]
    mixed = Cage(TRI, [(0, 1, 2), (1, 4, 3, 2)])
    with pytest.raises(CageError, match="faces that are not triangles: 1"):
        LOOP.plan(mixed, 2)
    with pytest.raises(CageError, match="triangle"):
        LOOP.limit_masks(mixed)


@pytest.mark.parametrize("faces, words", [
    ([(0, 1)], "fewer than 3 points"),
    ([(0, 1, 1)], "repeated vertex"),
    ([(0, 1, 9)], "out of range"),
    ([(0, 1, 2), (1, 0, 3), (0, 1, 4)], "non-manifold edges"),
    ([(0, 1, 2), (0, 1, 3)], "inconsistent orientation"),
])
def test_bad_triangle_faces(faces, words):
    with pytest.raises(CageError, match=words):
        LOOP.refine(Cage(TRI, faces), 1)


def test_bad_triangle_cages():
    p = TRI.copy()
    p[1, 0] = np.nan
    with pytest.raises(CageError, match="NaN or infinite coordinates at points: 1"):
        Cage(p, [(0, 1, 2)])
    bow = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0]], float)
    with pytest.raises(CageError, match="non-manifold vertices"):
        Cage(bow, [(0, 1, 2), (0, 3, 4)])
    for bad in (-1.0, float("nan")):
        with pytest.raises(CageError, match="sharpness must be >= 0"):
            Cage(TRI[:3], [(0, 1, 2)], sharpness={(0, 1): bad})
        with pytest.raises(CageError, match="corner sharpness must be >= 0"):
            Cage(TRI[:3], [(0, 1, 2)], corner_sharpness={0: bad})
    with pytest.raises(CageError, match="not edges of the cage"):
        Cage(TRI[:4], [(0, 1, 2), (1, 3, 2)], sharpness={(0, 3): 1.0})
    with pytest.raises(CageError, match="levels must be >= 0"):
        LOOP.refine(Cage(TRI[:3], [(0, 1, 2)]), -1)
    with pytest.warns(UserWarning, match="dropped 2 unused points"):
        c = Cage(TRI, [(0, 1, 2)])
    assert LOOP.refine(c, 2).n_vertices == 15


def test_output_size_is_refused_before_allocating():
    old = OUTPUT_LIMIT["points"]
    try:
        set_output_limit(1000)
        cage = Cage(*icosahedron())
        assert LOOP.estimate(cage, 3) == 642
        LOOP.refine(cage, 3)
        with pytest.raises(CageError, match="output size: 4 levels of loop would make 2,562"):
            LOOP.refine(cage, 4)
    finally:
        set_output_limit(old)


# ---- boundary modes and holes ------------------------------------------------------------------
def test_boundary_modes():
    pts, faces = tri_grid(3, 4)
    corner = 3                                   # (0, n-1): one face, neighbours 2 and 7
    assert sum(corner in f for f in faces) == 1
    only = LOOP.refine(Cage(pts, faces), 1)
    nb = [2, 7]
    assert np.allclose(only.points[corner], 0.75 * pts[corner] + 0.125 * pts[nb].sum(0))
    pinned = Cage(pts, faces, boundary="edge-and-corner")
    for k in (1, 3):
        assert np.allclose(LOOP.refine(pinned, k).points[corner], pts[corner], atol=1e-14)
    assert np.allclose(LOOP.refine(pinned, 1, limit=True).points[corner], pts[corner])
    # the other corner with one face: (m-1, 0) = 8
    assert np.allclose(LOOP.refine(pinned, 2).points[8], pts[8])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        none = Cage(pts, faces, boundary="none")
    out = LOOP.refine(none, 2)
    assert np.abs(out.points - LOOP.refine(Cage(pts, faces), 2).points).max() < 1e-15
    # every cage face touches the boundary of this small grid: all are holes, at every level
    assert out.face_holes.all() and not visible_faces(out).any()


def test_boundary_mode_none_makes_holes_of_the_faces_at_the_boundary():
    pts, faces = tri_grid(5, 5)
    none = Cage(pts, faces, boundary="none")
    bdv = none.topology.boundary_vertex_mask
    expect = np.array([bdv[list(f)].any() for f in faces])
    assert 0 < expect.sum() < len(faces)
    for k in (0, 1, 2):
        out = LOOP.refine(none, k)
        holes = out.face_holes if k else visible_faces(out) == False   # noqa: E712
        assert holes.sum() == expect.sum() * 4 ** k
        assert np.array_equal(visible_faces(out), ~holes)
        # the faces emitted are those not at the boundary: their triangles
        tri = out.triangles()[visible_faces(out)]
        assert len(tri) == (len(faces) - expect.sum()) * 4 ** k
    # boundary edges tagged infinitely sharp are kept (OpenSubdiv)
    bd_sharp = {tuple(e): INF for e in none.boundary_edges.tolist()}
    kept = Cage(pts, faces, boundary="none", sharpness=bd_sharp)
    assert not LOOP.refine(kept, 2).face_holes.any()


def test_hole_tags_are_carried_to_children():
    pts, faces = icosahedron()
    cage = Cage(pts, faces, holes=[3, 7])
    out = LOOP.refine(cage, 3)
    assert out.face_holes.sum() == 2 * 64
    plain = LOOP.refine(Cage(pts, faces), 3)
    assert np.abs(out.points - plain.points).max() == 0      # holes do not change the geometry
    # one level: the children of face f are the corner faces 3f .. 3f+2 and the middle n_h + f
    one = LOOP.refine(cage, 1).face_holes
    nh = 3 * len(faces)
    assert set(np.flatnonzero(one)) == {9, 10, 11, 21, 22, 23, nh + 3, nh + 7}
