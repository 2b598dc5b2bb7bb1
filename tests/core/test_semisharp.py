"""Semi-sharp creases and corners, crease methods and boundary modes (SPEC §6, OpenSubdiv's
``Sdc::Crease``), for Catmull-Clark and Loop.

- Integer sharpness s is, step by step, the same as infinitely sharp features for s levels and
  smooth ones afterwards (the reference is built here by refining with ``inf`` and resetting the
  sharpness of the descendants by hand).
- Fractional sharpness is continuous: a crease of sharpness s moves its surface continuously as s
  goes 0 -> 1 -> 2 (a Lipschitz bound that does not grow when the sweep is refined), and one level
  is affine in s on [0, 1].
- OpenSubdiv's rules in detail: Chaikin's per-end decay, the edge rule when both children stay
  sharp, the transition weight (mean of the vanishing sharpness), >= 10 as infinite, boundary
  modes and holes.
"""

import numpy as np
import pytest

from SubdivWorkbench.core import Cage, make_subdivider
from SubdivWorkbench.core.schemes._sharp import LevelSharpness, visible_faces

from . import shapes
from .shapes import CUBE_FACES, CUBE_POINTS, open_grid

INF = float("inf")
CC = make_subdivider("catmull-clark")
LOOP = make_subdivider("loop")


def octahedron():
    pts = np.array([[1, 0, 0], [0, 1.2, 0], [-1, 0, 0], [0, -1.1, 0], [0, 0, 0.9],
                    [0, 0, -1]], float)
    faces = [(0, 1, 4), (1, 2, 4), (2, 3, 4), (3, 0, 4), (1, 0, 5), (2, 1, 5), (3, 2, 5),
             (0, 3, 5)]
    return pts, faces


def tri_grid(m, n, seed=1):
    rng = np.random.default_rng(seed)
    return shapes.tri_grid(m, n, lambda i, j: 0.4 * rng.standard_normal(i.shape))


# cages with sharpness features: (scheme, points, faces, edge sharpness, vertex sharpness)
def cases(s=None):
    """Each scheme on a closed and an open cage; ``s`` None gives integer sharpness 1..3."""
    def val(k):
        return float(k) if s is None else s
    cube = (CC, CUBE_POINTS * [1, 1.3, 0.8], CUBE_FACES,
            {(0, 1): val(1), (1, 3): val(2), (3, 2): val(3), (4, 5): val(2)}, {6: val(2)})
    grid_q = (CC, *open_grid(5, 5),
              {(6, 7): val(1), (7, 8): val(2), (7, 12): val(3), (12, 17): val(1)}, {18: val(1)})
    octa = (LOOP, *octahedron(), {(0, 1): val(1), (1, 2): val(2), (2, 3): val(3), (0, 4): val(2)},
            {5: val(2)})
    grid_t = (LOOP, *tri_grid(5, 5),
              {(6, 7): val(1), (7, 8): val(2), (7, 12): val(3), (12, 18): val(1)}, {16: val(1)})
    return [cube, grid_q, octa, grid_t]


IDS = ["cc-cube", "cc-grid", "loop-octahedron", "loop-grid"]


def stepwise_reference(sub, cage, levels):
    """Points after each level, every feature of integer sharpness s infinitely sharp for the
    first s levels and smooth afterwards (descendants of edge e: child edges 2e, 2e + 1)."""
    s_e, s_v = cage.edge_sharpness, cage.vertex_sharpness
    origin = np.arange(cage.n_edges)
    vorigin = np.arange(cage.n_vertices)

    def marked(k, cur_topology, pts):
        es = np.where((origin >= 0) & (s_e[np.maximum(origin, 0)] > k), INF, 0.0)
        vs = np.where((vorigin >= 0) & (s_v[np.maximum(vorigin, 0)] > k), INF, 0.0)
        return Cage.from_topology(pts, cur_topology, edge_sharpness=es, vertex_sharpness=vs,
                                  boundary=cage.boundary, crease_method=cage.crease_method)

    cur = marked(0, cage.topology, cage.points)
    out = []
    for k in range(levels):
        step, child = sub.step(cur)
        pts = step.apply(cur.points)
        new = np.full(child.n_edges, -1)
        new[0:2 * cur.n_edges:2] = origin
        new[1:2 * cur.n_edges:2] = origin
        origin = new
        vorigin = np.concatenate([vorigin, np.full(child.n_vertices - cur.n_vertices, -1)])
        cur = marked(k + 1, child.topology, pts)
        out.append(pts)
    return out


@pytest.mark.parametrize("case", cases(), ids=IDS)
def test_integer_sharpness_is_sharp_for_s_levels_then_smooth(case):
    sub, pts, faces, sharp, corner = case
    cage = Cage(pts, faces, sharpness=sharp, corner_sharpness=corner)
    ref = stepwise_reference(sub, cage, 5)
    for k, expect in enumerate(ref, start=1):
        got = sub.refine(cage, k).points
        assert np.abs(got - expect).max() < 1e-12, k
    # and it differs from both the all-sharp and the all-smooth surface
    sharp_all = Cage(pts, faces, sharpness={e: INF for e in sharp}, corner_sharpness={
        v: INF for v in corner})
    assert np.abs(sub.refine(sharp_all, 5).points - ref[-1]).max() > 1e-3
    assert np.abs(sub.refine(Cage(pts, faces), 5).points - ref[-1]).max() > 1e-3


@pytest.mark.parametrize("case", cases(), ids=IDS)
def test_sharpness_ten_is_infinite(case):
    sub, pts, faces, sharp, corner = case
    ten = Cage(pts, faces, sharpness={e: 10.0 for e in sharp}, corner_sharpness={
        v: 12.0 for v in corner})
    inf = Cage(pts, faces, sharpness={e: INF for e in sharp}, corner_sharpness={
        v: INF for v in corner})
    out = sub.refine(ten, 4)
    assert np.abs(out.points - sub.refine(inf, 4).points).max() == 0
    assert np.isinf(out.edge_sharpness[out.edge_sharpness > 0]).all()
    assert np.isinf(out.vertex_sharpness[out.vertex_sharpness > 0]).all()


def sweep(sub, pts, faces, sharp_of, corner_of, values, method, levels=3):
    out = []
    for s in values:
        cage = Cage(pts, faces, sharpness=sharp_of(s), corner_sharpness=corner_of(s),
                    crease_method=method)
        out.append(sub.refine(cage, levels).points)
    return np.array(out)


def lipschitz(samples, values):
    d = np.abs(np.diff(samples, axis=0)).max(axis=(1, 2))
    return (d / np.diff(values)).max()


@pytest.mark.parametrize("method", ["uniform", "chaikin"])
@pytest.mark.parametrize("case", cases(1.0), ids=IDS)
def test_fractional_sharpness_is_continuous(case, method):
    """Points move continuously as a crease's sharpness s goes 0 -> 1 -> 2 -> 2.5: the largest
    difference quotient stays the same when the sweep is five times finer (a jump would make it
    five times larger), and it is bounded by the cage size."""
    sub, pts, faces, sharp, corner = case

    def sharp_of(s):
        return {e: s for e in sharp}

    def corner_of(s):
        return {v: s for v in corner}

    coarse = np.linspace(0.0, 2.5, 51)
    fine = np.linspace(0.0, 2.5, 251)
    Lc = lipschitz(sweep(sub, pts, faces, sharp_of, corner_of, coarse, method), coarse)
    Lf = lipschitz(sweep(sub, pts, faces, sharp_of, corner_of, fine, method), fine)
    size = np.ptp(pts, axis=0).max()
    assert Lf < 1.25 * Lc + 1e-9 and Lc < size
    assert Lc > 1e-3                     # the points do move with s


@pytest.mark.parametrize("case", cases(1.0), ids=IDS)
def test_one_level_is_affine_in_sharpness_between_0_and_1(case):
    """For 0 <= s <= 1 every rule is the blend s * sharp + (1 - s) * smooth (edges, crease
    vertices with the parent's weight s, corners)."""
    sub, pts, faces, sharp, corner = case

    def level1(s):
        return sub.refine(Cage(pts, faces, sharpness={e: s for e in sharp},
                               corner_sharpness={v: s for v in corner}), 1).points

    p0, p1 = level1(0.0), level1(1.0)
    for s in (0.25, 0.5, 0.9):
        assert np.abs(level1(s) - ((1 - s) * p0 + s * p1)).max() < 1e-13


# ---- OpenSubdiv's rules in detail -------------------------------------------------------------
def test_chaikin_decays_each_end_by_the_mean_of_the_other_semi_sharp_edges():
    pts, faces = open_grid(5, 5)
    # at vertex 12: edges to 7 (2.0), 13 (1.0), 17 (inf); 11 and others smooth
    cage = Cage(pts, faces, sharpness={(7, 12): 2.0, (12, 13): 1.0, (12, 17): INF},
                crease_method="chaikin")
    sh = LevelSharpness(cage)
    ev = cage.edges.tolist()

    def child(a, b, at):
        e = ev.index([a, b]) if [a, b] in ev else ev.index([b, a])
        return sh.edge_child[e, ev[e].index(at)]

    assert child(7, 12, 12) == pytest.approx(0.75 * 2.0 + 0.25 * 1.0 - 1)     # 0.75
    assert child(12, 13, 12) == pytest.approx(0.75 * 1.0 + 0.25 * 2.0 - 1)    # 0.25
    assert child(7, 12, 7) == pytest.approx(1.0)         # no other semi-sharp edge: s - 1
    assert child(12, 13, 13) == 0.0
    assert np.isinf(child(12, 17, 12))
    uniform = LevelSharpness(Cage(pts, faces, sharpness={(7, 12): 2.0, (12, 13): 1.0}))
    finite = uniform.edge_child[np.isfinite(uniform.edge_child) & (uniform.edge_child > 0)]
    assert sorted(finite.tolist()) == [1.0, 1.0]


def test_chaikin_ignores_the_given_sharpness_of_boundary_edges():
    pts, faces = open_grid(4, 4)
    # vertex 1 is on the boundary: boundary edges (0, 1), (1, 2) tagged 3.0 are infinite anyway
    cage = Cage(pts, faces, sharpness={(1, 5): 2.0, (0, 1): 3.0, (1, 2): 3.0},
                crease_method="chaikin")
    sh = LevelSharpness(cage)
    e = cage.topology.edge_lookup([(1, 5)])[0]
    end = list(cage.edges[e]).index(1)
    assert sh.edge_child[e, end] == pytest.approx(1.0)


def test_chaikin_edge_whose_children_stay_sharp_is_a_crease():
    """OpenSubdiv's edge rule: the midpoint whenever both child edges are sharp, even for s < 1."""
    pts, faces = open_grid(5, 5)
    sharp = {(6, 7): 3.0, (7, 8): 0.9, (8, 9): 3.0}
    cage = Cage(pts, faces, sharpness=sharp, crease_method="chaikin")
    sh = LevelSharpness(cage)
    e = cage.topology.edge_lookup([(7, 8)])[0]
    assert (sh.edge_child[e] > 0).all() and sh.edge_weight[e] == 1.0
    out = CC.refine(cage, 1)
    assert np.allclose(out.points[cage.n_vertices + e], 0.5 * (pts[7] + pts[8]))
    uni = LevelSharpness(Cage(pts, faces, sharpness=sharp))
    assert uni.edge_weight[e] == pytest.approx(0.9)


def test_chaikin_edge_with_one_child_decayed_keeps_opensubdivs_weight_s():
    """OpenSubdiv's ComputeEdgeVertexMask blends with the parent sharpness unclamped: s = 1.2 whose
    child at one end decays to 0 (the other edge there is 0.2) weighs the midpoint by 1.2."""
    pts, faces = open_grid(5, 5)
    cage = Cage(pts, faces, sharpness={(6, 7): 0.2, (7, 8): 1.2}, crease_method="chaikin")
    sh = LevelSharpness(cage)
    e = cage.topology.edge_lookup([(7, 8)])[0]
    ends = dict(zip(cage.edges[e].tolist(), sh.edge_child[e].tolist()))
    assert ends[7] == 0.0 and ends[8] == pytest.approx(0.2)
    assert sh.edge_weight[e] == pytest.approx(1.2)
    smooth = CC.refine(Cage(pts, faces), 1).points[cage.n_vertices + e]
    mid = 0.5 * (pts[7] + pts[8])
    assert np.allclose(CC.refine(cage, 1).points[cage.n_vertices + e], 1.2 * mid - 0.2 * smooth)


def test_transition_weight_is_the_mean_of_the_vanishing_sharpness():
    pts, faces = tri_grid(5, 5)
    v, a, b = 12, 7, 17
    sharp = {(v, a): 0.4, (v, b): 0.8}
    cage = Cage(pts, faces, sharpness=sharp)
    smooth = LOOP.refine(Cage(pts, faces), 1).points[v]
    crease = 0.75 * pts[v] + 0.125 * (pts[a] + pts[b])
    assert np.allclose(LOOP.refine(cage, 1).points[v], 0.6 * crease + 0.4 * smooth)
    # one vanishing (0.5), one staying (2.0): child rule dart (smooth), weight 0.5
    cage = Cage(pts, faces, sharpness={(v, a): 0.5, (v, b): 2.0})
    assert np.allclose(LOOP.refine(cage, 1).points[v], 0.5 * crease + 0.5 * smooth)
    # a semi-sharp corner: vertex sharpness 0.3 blends V with the smooth point
    cage = Cage(pts, faces, corner_sharpness={v: 0.3})
    assert np.allclose(LOOP.refine(cage, 1).points[v], 0.3 * pts[v] + 0.7 * smooth)
    cc = Cage(*open_grid(5, 5), corner_sharpness={12: 2.5})
    plain = CC.refine(Cage(*open_grid(5, 5)), 3)
    out = CC.refine(cc, 3)
    p = cc.points[12]
    assert np.allclose(CC.refine(cc, 2).points[12], p)         # corner while >= 1
    s2 = CC.refine(cc, 2)                                     # vertex sharpness 0.5 now
    smooth_at_2 = CC.step(Cage.from_topology(s2.points, s2.topology))[0].apply(s2.points)[12]
    assert np.allclose(out.points[12], 0.5 * p + 0.5 * smooth_at_2)
    assert not np.allclose(out.points[12], plain.points[12])


# ---- boundary modes and holes (both schemes) ---------------------------------------------------
@pytest.mark.parametrize("sub, make", [(CC, lambda: open_grid(5, 4)),
                                       (LOOP, lambda: tri_grid(5, 4))], ids=["cc", "loop"])
def test_boundary_modes_for_both_schemes(sub, make):
    pts, faces = make()
    t = Cage(pts, faces).topology
    corners = np.flatnonzero(t.boundary_vertex_mask & (t.vertex_face_count == 1))
    assert len(corners) >= 2
    only = sub.refine(Cage(pts, faces), 3)
    pinned = sub.refine(Cage(pts, faces, boundary="edge-and-corner"), 3)
    assert np.abs(pinned.points[corners] - pts[corners]).max() < 1e-14
    assert np.abs(only.points[corners] - pts[corners]).min() > 1e-3
    lim = sub.refine(Cage(pts, faces, boundary="edge-and-corner"), 2, limit=True)
    assert np.abs(lim.points[corners] - pts[corners]).max() < 1e-14
    # none: the geometry of edge-only; every face at a boundary vertex (and its children) a hole
    none = Cage(pts, faces, boundary="none")
    out = sub.refine(none, 2)
    assert np.abs(out.points - sub.refine(Cage(pts, faces), 2).points).max() < 1e-15
    at_bd = np.array([t.boundary_vertex_mask[list(f)].any() for f in faces])
    assert out.face_holes.sum() == 16 * at_bd.sum()          # 4 children a face, 2 levels
    assert np.array_equal(visible_faces(out), ~out.face_holes)
    assert visible_faces(out).any()
    assert np.array_equal(visible_faces(none), ~at_bd)      # also on the cage itself


def test_holes_of_catmull_clark_are_carried_to_children():
    cage = Cage(CUBE_POINTS, CUBE_FACES, holes=[2])
    out = CC.refine(cage, 2)
    assert out.face_holes.sum() == 16
    assert np.abs(out.points - CC.refine(Cage(CUBE_POINTS, CUBE_FACES), 2).points).max() == 0
