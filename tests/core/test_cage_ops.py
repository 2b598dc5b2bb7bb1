"""Cage operations (core/cage_ops.py): counts and Euler characteristic, manifold results, values
that follow their elements (checked by the 3-D points they join), refusals that name the problem.

References are independent of the code under test: counts from the faces as Python sets, points
from the cube's known coordinates."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from SubdivWorkbench.core import Cage, CageError, subdivide
from SubdivWorkbench.core import cage_ops as ops

from .shapes import CUBE_FACES, CUBE_POINTS, mixed_cage, open_grid, torus

INF = float("inf")


def cube(**kw):
    return Cage(CUBE_POINTS, CUBE_FACES, **kw)


def counts(cage):
    return cage.n_vertices, cage.n_edges, cage.n_faces


def edge_set(faces):
    out = set()
    for f in faces:
        for a, b in zip(f, f[1:] + f[:1]):
            out.add(frozenset((a, b)))
    return out


def values_by_points(cage, values):
    """{frozenset of the two 3-D points: value} of the edges where ``values`` is nonzero."""
    out = {}
    for (i, j), v in values.items():
        out[frozenset((tuple(cage.points[i]), tuple(cage.points[j])))] = v
    return out


def check_valid(cage):
    """Rebuilt from its faces (all checks again) and refined once without error."""
    again = Cage(cage.points, cage.faces)
    assert counts(again) == counts(cage)
    assert subdivide(cage, "catmull-clark", 1).n_faces == int(cage.face_sizes.sum())


# ---- extrude -------------------------------------------------------------------------------------
def test_extrude_one_face_of_the_cube():
    c = cube(sharpness={(0, 1): 2.0, (2, 3): INF}, corner_sharpness={0: 3.0})
    e = ops.extrude_faces(c, [0], 0.5)
    out = e.cage
    assert counts(out) == (12, 20, 10)
    assert out.euler_characteristic == 2 and out.n_boundary_loops == 0
    check_valid(out)
    # face 0 lies in x = 0 with outward normal -x: it moves to x = -0.5, same y, z
    moved = out.points[list(out.faces[0])]
    np.testing.assert_allclose(moved[:, 0], -0.5)
    np.testing.assert_allclose(moved[:, 1:], CUBE_POINTS[list(CUBE_FACES[0])][:, 1:])
    assert sorted(e.new_faces.tolist()) == [0]
    # creases stay at the base: the same two 3-D points
    assert values_by_points(out, out.sharpness) == values_by_points(c, c.sharpness)
    assert out.corner_sharpness == {0: 3.0}
    np.testing.assert_array_equal(out.points[0], [0, 0, 0])


def test_extrude_region_moves_as_one_block():
    c = cube()
    e = ops.extrude_faces(c, [0, 2], 1.0)        # x = 0 and y = 0 faces share edge 0-1
    out = e.cage
    # rim of the two quads: 6 points, 6 edges -> V + 6, E + 6 + 6, F + 6
    assert counts(out) == (14, 24, 12)
    assert out.euler_characteristic == 2
    check_valid(out)
    # the shared edge's points move along the averaged normal (-1, -1, 0) / sqrt 2
    s = 1 / math.sqrt(2)
    top = {tuple(np.round(p, 9)) for p in out.points[8:]}
    assert (round(-s, 9), round(-s, 9), 0.0) in top and (round(-s, 9), round(-s, 9), 1.0) in top


def test_extrude_on_an_open_grid_keeps_the_boundary_open():
    P, F = open_grid(3, 3)                     # 2 x 2 quads
    c = Cage(P, F)
    e = ops.extrude_faces(c, range(c.n_faces), 0.3)     # a plane into an open box
    out = e.cage
    rim = len(c.boundary_edges)
    assert rim == 8
    assert counts(out) == (c.n_vertices + rim, c.n_edges + 2 * rim, c.n_faces + rim)
    assert out.n_boundary_loops == 1
    check_valid(out)


def test_negative_extrude_goes_inwards():
    out = ops.extrude_faces(cube(), [1], -0.25).cage   # face 1 at x = 1
    np.testing.assert_allclose(out.points[list(out.faces[1])][:, 0], 0.75)


# ---- inset ---------------------------------------------------------------------------------------
def test_inset_one_face():
    c = cube(sharpness={(0, 1): 2.0})
    out = ops.inset_faces(c, [0], 0.2).cage
    assert counts(out) == (12, 20, 10)
    check_valid(out)
    inner = out.points[list(out.faces[0])]
    np.testing.assert_allclose(inner[:, 0], 0.0)                    # stays in the face's plane
    np.testing.assert_allclose(np.sort(inner[:, 1]), [0.2, 0.2, 0.8, 0.8])
    np.testing.assert_allclose(np.sort(inner[:, 2]), [0.2, 0.2, 0.8, 0.8])
    assert values_by_points(out, out.sharpness) == values_by_points(c, c.sharpness)


def test_inset_region_of_a_grid_keeps_inner_points():
    P, F = open_grid(5, 5)                     # 4 x 4 quads, 25 points
    P[:, 2] = 0.0
    c = Cage(P, F)
    # the 2 x 2 block in the middle: one inner point, rim of 8 points
    block = [f for f, face in enumerate(F) if set(face) <= {6, 7, 8, 11, 12, 13, 16, 17, 18}]
    assert len(block) == 4
    out = ops.inset_faces(c, block, 0.1).cage
    assert counts(out) == (c.n_vertices + 8, c.n_edges + 16, c.n_faces + 8)
    np.testing.assert_array_equal(out.points[12], c.points[12])     # the centre stays
    check_valid(out)
    # the rim moved 0.1 inwards, in the plane: the new rim spans [1.1, 2.9] in x and y
    rim = out.points[c.n_vertices:]
    np.testing.assert_allclose(rim[:, 2], 0.0)
    np.testing.assert_allclose([rim[:, 0].min(), rim[:, 0].max()], [1.1, 2.9])


# ---- loop cut and split --------------------------------------------------------------------------
@pytest.mark.parametrize("t", [0.5, 0.25])
def test_loop_cut_on_the_cube(t):
    c = cube(sharpness={(0, 1): 2.0}, holes=[2])
    e = ops.loop_cut(c, (0, 1), t)                  # edge 0-1 runs along z from z = 0
    out = e.cage
    assert counts(out) == (12, 20, 10)
    assert out.euler_characteristic == 2
    check_valid(out)
    np.testing.assert_allclose(out.points[8:, 2], t)                  # every new point at z = t
    assert len(e.new_edges) == 4 and len(e.new_points) == 4
    # the crease is split: both halves sharp, joining the known points
    expect = {frozenset({(0.0, 0.0, 0.0), (0.0, 0.0, t)}): 2.0,
              frozenset({(0.0, 0.0, t), (0.0, 0.0, 1.0)}): 2.0}
    assert values_by_points(out, out.sharpness) == expect
    # face 2 (a hole, in the ring) is split: both halves are holes
    assert out.face_holes.sum() == 2 and out.face_holes[2]


def test_loop_cut_from_the_other_end_measures_from_there():
    out = ops.loop_cut(cube(), (1, 0), 0.25).cage
    np.testing.assert_allclose(out.points[8:, 2], 0.75)


def test_loop_cut_on_a_torus_is_a_closed_ring():
    P, F = torus(4, 6)
    c = Cage(P, F)
    e = ops.loop_cut(c, tuple(c.edges[0]))
    assert e.cage.euler_characteristic == 0
    ring = len(e.new_points)
    assert ring in (4, 6)
    assert counts(e.cage) == (c.n_vertices + ring, c.n_edges + 2 * ring, c.n_faces + ring)
    check_valid(e.cage)


def test_loop_cut_on_an_open_grid_runs_boundary_to_boundary():
    P, F = open_grid(4, 3)                     # 3 x 2 quads
    c = Cage(P, F)
    e = ops.loop_cut(c, (0, 1))                # a boundary edge: the ring crosses 3 quads
    n = len(e.new_points)
    assert n == 4
    assert counts(e.cage) == (c.n_vertices + n, c.n_edges + 2 * n - 1, c.n_faces + n - 1)
    assert e.cage.n_boundary_loops == 1
    check_valid(e.cage)


def test_loop_cut_stops_at_non_quads_and_they_gain_the_point():
    P, F = mixed_cage()
    c = Cage(P, F)
    # a vertical quad edge: the ring runs around the prism's quads up to the split quad's triangles
    e = ops.loop_cut(c, (2, 7))
    out = e.cage
    check_valid(out)
    assert out.euler_characteristic == 2
    sizes_before = sorted(c.face_sizes.tolist())
    sizes_after = sorted(out.face_sizes.tolist())
    assert sizes_before.count(3) == 2 and sizes_after.count(3) == 0      # triangles gained a side
    assert sizes_after.count(5) == 2                                     # the pentagons are intact


def test_split_edge():
    c = cube(sharpness={(0, 1): INF}, knots={(0, 1): 0.5, (1, 0): 2.0})
    e = ops.split_edge(c, (0, 1), 0.25)
    out = e.cage
    assert counts(out) == (9, 13, 6)
    assert sorted(out.face_sizes.tolist()) == [4, 4, 4, 4, 5, 5]
    np.testing.assert_allclose(out.points[8], [0, 0, 0.25])
    assert set(map(frozenset, out.sharpness)) == {frozenset((0, 8)), frozenset((1, 8))}
    assert set(out.sharpness.values()) == {INF}
    k = out.knots
    assert k[(0, 8)] == 0.5 and k[(8, 0)] == 2.0       # the end at 0 keeps 0's interval
    assert k[(8, 1)] == 0.5 and k[(1, 8)] == 2.0
    check_valid(out)


# ---- delete and merge ----------------------------------------------------------------------------
def test_delete_a_face_opens_the_cube():
    c = cube(sharpness={(4, 6): 1.5}, corner_sharpness={7: 2.0}, holes=[5])
    e = ops.delete_faces(c, [0])
    out = e.cage
    assert counts(out) == (8, 12, 5)
    assert out.n_boundary_loops == 1 and len(out.boundary_edges) == 4
    assert values_by_points(out, out.sharpness) == values_by_points(c, c.sharpness)
    assert out.face_holes.tolist() == [False] * 4 + [True]            # face 5 -> 4
    assert e.face_map.tolist() == [-1, 0, 1, 2, 3, 4]
    (corner, value), = out.corner_sharpness.items()
    assert value == 2.0 and tuple(out.points[corner]) == (1, 1, 1)


def test_delete_drops_unused_points_with_a_map():
    P, F = open_grid(4, 2)                     # three quads in a row: 8 points
    c = Cage(P, F, corner_sharpness={7: 1.0})
    e = ops.delete_faces(c, [0])
    assert counts(e.cage) == (6, 7, 2)
    assert (e.point_map == -1).sum() == 2
    kept = e.point_map >= 0
    np.testing.assert_array_equal(e.cage.points[e.point_map[kept]], c.points[kept])
    assert e.cage.corner_sharpness == {int(e.point_map[7]): 1.0}


def test_delete_that_leaves_a_bowtie_is_refused():
    P, F = open_grid(3, 3)                     # 2 x 2 quads
    c = Cage(P, F)
    before = c.points.copy(), c.face_indices.copy()
    with pytest.raises(CageError, match="non-manifold"):
        ops.delete_faces(c, [0, 3])            # the other two meet at the centre only
    np.testing.assert_array_equal(c.points, before[0])
    np.testing.assert_array_equal(c.face_indices, before[1])


def test_merge_the_ends_of_an_edge():
    c = cube(sharpness={(0, 2): 2.0, (1, 3): 3.0}, corner_sharpness={0: 1.0, 1: 4.0})
    e = ops.merge_vertices(c, 0, 1)
    out = e.cage
    assert counts(out) == (7, 11, 6) and out.euler_characteristic == 2
    assert e.point_map[0] == e.point_map[1]
    np.testing.assert_allclose(out.points[e.point_map[0]], [0, 0, 0.5])
    assert sorted(out.face_sizes.tolist()) == [3, 3, 4, 4, 4, 4]
    assert out.corner_sharpness == {int(e.point_map[0]): 4.0}
    check_valid(out)


def test_merge_removes_a_triangle_on_the_merged_edge():
    pts = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0.5, 0]]
    c = Cage(pts, [(0, 1, 2, 3), (1, 4, 2)], sharpness={(1, 4): 2.0, (0, 1): 1.0})
    e = ops.merge_vertices(c, 1, 4, at="first")
    assert counts(e.cage) == (4, 4, 1)
    assert e.face_map.tolist() == [0, -1]
    np.testing.assert_allclose(e.cage.points[e.point_map[1]], [1, 0, 0])
    assert values_by_points(e.cage, e.cage.sharpness) == {
        frozenset({(0.0, 0.0, 0.0), (1.0, 0.0, 0.0)}): 1.0}


def test_merge_that_pinches_the_boundary_is_refused():
    P, F = open_grid(3, 3)
    with pytest.raises(CageError, match="non-manifold"):
        ops.merge_vertices(Cage(P, F), 0, 8)     # opposite corners: two fans at one point


# ---- refusals name the problem and change nothing ------------------------------------------------
@pytest.mark.parametrize("call, match", [
    (lambda c: ops.extrude_faces(c, range(6), 1.0), "no boundary"),
    (lambda c: ops.extrude_faces(c, [], 1.0), "no faces"),
    (lambda c: ops.extrude_faces(c, [9], 1.0), "out of range"),
    (lambda c: ops.extrude_faces(c, [0], float("nan")), "finite"),
    (lambda c: ops.inset_faces(c, range(6), 0.1), "no boundary"),
    (lambda c: ops.delete_faces(c, range(6)), "empty"),
    (lambda c: ops.loop_cut(c, (0, 7)), "not an edge"),
    (lambda c: ops.loop_cut(c, (0, 1), 1.0), "strictly between"),
    (lambda c: ops.split_edge(c, (0, 1), 0.0), "strictly between"),
    (lambda c: ops.split_edge(c, (0, 1), "half"), "must be a number"),
    (lambda c: ops.inset_faces(c, [0], None), "must be a number"),
    (lambda c: ops.extrude_faces(c, ["a"], 1.0), "integer indices"),
    (lambda c: ops.merge_vertices(c, 0, 0), "itself"),
    (lambda c: ops.merge_vertices(c, 0, 3), "repeat a vertex"),
    (lambda c: ops.merge_vertices(c, 0, 99), "out of range"),
    (lambda c: ops.move_points(c, [0], delta=[1, 2]), "delta"),
])
def test_refusals(call, match):
    c = cube(sharpness={(0, 1): 2.0})
    pts, fi, sharp = c.points.copy(), c.face_indices.copy(), c.edge_sharpness.copy()
    with pytest.raises(CageError, match=match):
        call(c)
    np.testing.assert_array_equal(c.points, pts)
    np.testing.assert_array_equal(c.face_indices, fi)
    np.testing.assert_array_equal(c.edge_sharpness, sharp)


def test_loop_cut_between_two_non_quads_is_refused():
    P, F = mixed_cage()
    c = Cage(P, F)
    with pytest.raises(CageError, match="no quad on either side"):
        ops.loop_cut(c, (0, 6))                 # the diagonal between the two triangles


# ---- moving --------------------------------------------------------------------------------------
def test_move_and_transform_points():
    c = cube(sharpness={(0, 1): 2.0})
    out = ops.move_points(c, [0, 1], delta=[1, 0, 0]).cage
    np.testing.assert_allclose(out.points[[0, 1]], [[1, 0, 0], [1, 0, 1]])
    assert out.sharpness == c.sharpness and out.topology is c.topology
    out = ops.move_points(c, [7], positions=[[2, 2, 2]]).cage
    np.testing.assert_allclose(out.points[7], [2, 2, 2])
    # a quarter turn about x through the centroid (1, .5, .5) of face 1: (1, 0, 0) -> (1, 1, 0)
    rx = np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]], float)
    face = list(CUBE_FACES[1])
    out = ops.transform_points(c, face, rx).cage
    np.testing.assert_allclose(out.points[4], [1, 1, 0], atol=1e-12)
    out = ops.transform_points(c, face, scale=0.5).cage
    np.testing.assert_allclose(out.points[4], [1, 0.25, 0.25])


# ---- properties ----------------------------------------------------------------------------------
TORUS = torus(6, 6)


@settings(max_examples=60, deadline=None)
@given(st.sets(st.integers(0, 35), min_size=1, max_size=35))
def test_delete_counts(deleted):
    P, F = TORUS
    c = Cage(P, F)
    kept = [tuple(f) for k, f in enumerate(F) if k not in deleted]
    used = {v for f in kept for v in f}
    # independent: a vertex whose remaining faces form more than one fan is non-manifold;
    # count the fans as runs around the vertex's four quads of the 6 x 6 torus
    bad = False
    for v in used:
        around = [k for k, f in enumerate(F) if v in f]
        present = [k not in deleted for k in around]
        # four quads around v, ordered ccw: build the order by shared edges
        order = [around[0]]
        while len(order) < len(around):
            last = F[order[-1]]
            nxt = [k for k in around if k not in order
                   and len(set(F[k]) & set(last)) == 2]
            order.append(nxt[0])
        present = [k not in deleted for k in order]
        runs = sum(1 for a, b in zip(present, present[1:] + present[:1]) if a and not b)
        if runs > 1:
            bad = True
    if bad:
        with pytest.raises(CageError, match="non-manifold"):
            ops.delete_faces(c, sorted(deleted))
        return
    e = ops.delete_faces(c, sorted(deleted))
    assert counts(e.cage) == (len(used), len(edge_set(kept)), len(kept))
    assert e.cage.n_vertices - e.cage.n_edges + e.cage.n_faces == \
        len(used) - len(edge_set(kept)) + len(kept)
    np.testing.assert_array_equal(e.cage.points[e.point_map[sorted(used)]], P[sorted(used)])


@settings(max_examples=60, deadline=None)
@given(st.sets(st.integers(0, 35), min_size=1, max_size=34), st.floats(-2, 2))
def test_extrude_counts(selected, distance):
    P, F = TORUS
    sharp = {(F[k][0], F[k][1]): 1.0 + k for k in range(0, 36, 5)}
    c = Cage(P, F, sharpness=sharp)
    # rim edges: edges of exactly one selected face
    use = {}
    for k in selected:
        for ed in edge_set([F[k]]):
            use[ed] = use.get(ed, 0) + 1
    rim = [ed for ed, n in use.items() if n == 1]
    per_vertex = {}
    for ed in rim:
        for v in ed:
            per_vertex[v] = per_vertex.get(v, 0) + 1
    if any(n > 2 for n in per_vertex.values()):       # the region touches itself at a vertex
        with pytest.raises(CageError, match="non-manifold"):
            ops.extrude_faces(c, sorted(selected), distance)
        return
    e = ops.extrude_faces(c, sorted(selected), distance)
    out = e.cage
    assert counts(out) == (c.n_vertices + len(per_vertex), c.n_edges + len(per_vertex) + len(rim),
                           c.n_faces + len(rim))
    assert out.euler_characteristic == 0
    # every crease outside the region, or on its rim, still joins the same two points
    before = values_by_points(c, c.sharpness)
    after = values_by_points(out, out.sharpness)
    inside = {frozenset(ed) for ed, n in use.items() if n == 2}
    for (i, j), s in c.sharpness.items():
        if frozenset((i, j)) not in inside:
            assert after[frozenset((tuple(P[i]), tuple(P[j])))] == s
    assert len(after) == len(before)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 71), st.floats(0.05, 0.95))
def test_loop_cut_counts_on_the_torus(edge_index, t):
    P, F = TORUS
    c = Cage(P, F)
    i, j = c.edges[edge_index]
    e = ops.loop_cut(c, (int(i), int(j)), t)
    assert len(e.new_points) == 6                      # every ring of the 6 x 6 torus has 6 quads
    assert counts(e.cage) == (36 + 6, 72 + 12, 36 + 6)
    assert e.cage.euler_characteristic == 0
    # each new point lies on its split edge at t from the i side
    pts = e.cage.points[e.new_points]
    assert np.isclose(np.linalg.norm(pts[0] - P[i]), t * np.linalg.norm(P[j] - P[i]))


CAGES = {"mixed": mixed_cage(), "grid": open_grid(5, 4), "torus": torus(4, 6),
         "cube": (CUBE_POINTS, CUBE_FACES)}


@settings(max_examples=80, deadline=None)
@given(st.sampled_from(sorted(CAGES)), st.integers(0, 10 ** 6), st.floats(0.05, 0.95))
def test_loop_cut_properties(name, pick, t):
    P, F = CAGES[name]
    c = Cage(P, F)
    e = int(pick % c.n_edges)
    i, j = (int(v) for v in c.edges[e])
    sides = [f for f in range(c.n_faces) if {i, j} <= set(F[f])]
    if all(len(F[f]) != 4 for f in sides):
        with pytest.raises(CageError, match="no quad on either side"):
            ops.loop_cut(c, (i, j), t)
        return
    edit = ops.loop_cut(c, (i, j), t)
    out = edit.cage
    k, q = len(edit.new_points), len(edit.new_edges)
    assert counts(out) == (c.n_vertices + k, c.n_edges + k + q, c.n_faces + q)
    assert out.euler_characteristic == c.euler_characteristic
    assert out.n_boundary_loops == c.n_boundary_loops
    np.testing.assert_array_equal(out.points[:c.n_vertices], c.points)
    # every new point splits an old edge at t or 1 - t, and the given edge at t from i
    for m in edit.new_points:
        nb = [v for v in range(c.n_vertices) if frozenset((v, int(m))) in edge_set(out.faces)]
        assert len(nb) == 2 and frozenset(nb) in edge_set(F)
        a, b = P[nb[0]], P[nb[1]]
        s = np.linalg.norm(out.points[m] - a) / np.linalg.norm(b - a)
        assert min(abs(s - t), abs(s - (1 - t))) < 1e-9
    assert any(np.allclose(out.points[m], P[i] + t * (P[j] - P[i])) for m in edit.new_points)
    check_valid(out)


@settings(max_examples=40, deadline=None)
@given(st.sets(st.integers(0, 35), min_size=1, max_size=34), st.floats(0.01, 0.2))
def test_inset_counts_and_old_points_stay(selected, amount):
    P, F = TORUS
    c = Cage(P, F)
    use = {}
    for k in selected:
        for ed in edge_set([F[k]]):
            use[ed] = use.get(ed, 0) + 1
    rim = [ed for ed, n in use.items() if n == 1]
    rim_points = {v for ed in rim for v in ed}
    if any(sum(v in ed for ed in rim) > 2 for v in rim_points):
        with pytest.raises(CageError, match="non-manifold"):
            ops.inset_faces(c, sorted(selected), amount)
        return
    out = ops.inset_faces(c, sorted(selected), amount).cage
    assert counts(out) == (c.n_vertices + len(rim_points), c.n_edges + len(rim_points) + len(rim),
                           c.n_faces + len(rim))
    np.testing.assert_array_equal(out.points[:c.n_vertices], P)      # nothing old moves


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 71))
def test_merging_the_ends_of_an_edge_of_the_torus(edge_index):
    P, F = TORUS
    c = Cage(P, F, corner_sharpness={v: 1.0 + v for v in range(36)})
    i, j = (int(v) for v in c.edges[edge_index])
    e = ops.merge_vertices(c, i, j)
    assert counts(e.cage) == (35, 71, 36)                  # two quads become triangles
    assert sorted(e.cage.face_sizes.tolist()) == [3, 3] + [4] * 34
    assert e.cage.euler_characteristic == 0
    np.testing.assert_allclose(e.cage.points[e.point_map[i]], (P[i] + P[j]) / 2)
    assert e.cage.corner_sharpness[int(e.point_map[i])] == 1.0 + max(i, j)
    others = [v for v in range(36) if v not in (i, j)]
    np.testing.assert_array_equal(e.cage.points[e.point_map[others]], P[others])


def test_an_edge_inside_the_region_moves_with_its_values():
    c = cube(sharpness={(0, 1): 1.5}, knots={(0, 1): 0.5, (1, 0): 2.0})
    out = ops.extrude_faces(c, [0, 2], 1.0).cage        # edge 0-1 lies between faces 0 and 2
    s = 1 / math.sqrt(2)
    (a, b), = out.sharpness
    ends = {tuple(np.round(out.points[v], 9)): v for v in (a, b)}
    low, high = ends[(round(-s, 9), round(-s, 9), 0.0)], ends[(round(-s, 9), round(-s, 9), 1.0)]
    assert out.sharpness[(a, b)] == 1.5
    assert out.knots[(low, high)] == 0.5 and out.knots[(high, low)] == 2.0


def test_individual_extrude_and_inset():
    c = cube(sharpness={(0, 1): 2.0})
    # faces 0 (x = 0) and 2 (y = 0) each on their own: 4 new points, 4 side quads each
    out = ops.extrude_faces(c, [0, 2], 1.0, individual=True).cage
    assert counts(out) == (16, 28, 14) and out.euler_characteristic == 2
    check_valid(out)
    np.testing.assert_allclose(out.points[list(out.faces[0])][:, 0], -1.0)
    np.testing.assert_allclose(out.points[list(out.faces[2])][:, 1], -1.0)
    assert values_by_points(out, out.sharpness) == values_by_points(c, c.sharpness)
    every = ops.extrude_faces(c, range(6), 0.5, individual=True).cage    # a closed cage too
    assert counts(every) == (32, 60, 30) and every.euler_characteristic == 2
    out = ops.inset_faces(c, [0, 2], 0.2, individual=True).cage
    assert counts(out) == (16, 28, 14)
    inner = out.points[list(out.faces[2])]                  # face 2 lies in y = 0
    np.testing.assert_allclose(inner[:, 1], 0.0)
    np.testing.assert_allclose(np.sort(inner[:, 0]), [0.2, 0.2, 0.8, 0.8])
    check_valid(out)
