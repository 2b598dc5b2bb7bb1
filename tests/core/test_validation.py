"""Every bad cage of SPEC §9 raises CageError with a message that names it."""

import warnings

import numpy as np
import pytest

from SubdivWorkbench.core import Cage, CageError, make_subdivider, set_output_limit

from .shapes import CUBE_FACES, CUBE_POINTS

SQUARE = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)


def test_cage_error_is_a_value_error():
    assert issubclass(CageError, ValueError)


@pytest.mark.parametrize("faces, words", [
    ([(0, 1)], "fewer than 3 points"),
    ([(0, 1, 1, 2)], "repeated vertex"),
    ([(0, 1, 7)], "out of range"),
    ([(0, 1, -1)], "out of range"),
    ([], "no faces"),
])
def test_bad_faces(faces, words):
    with pytest.raises(CageError, match=words):
        Cage(SQUARE, faces)


def test_nan_coordinates_named():
    p = SQUARE.copy()
    p[2, 1] = np.nan
    with pytest.raises(CageError, match="NaN or infinite coordinates at points: 2"):
        Cage(p, [(0, 1, 2, 3)])
    p[2, 1] = np.inf
    with pytest.raises(CageError, match="points: 2"):
        Cage(p, [(0, 1, 2, 3)])


def test_non_manifold_edge():
    pts = np.vstack([SQUARE, [[0.5, 0.5, 1], [0.5, 0.5, -1]]])
    faces = [(0, 1, 4), (1, 0, 5), (0, 1, 2)]
    with pytest.raises(CageError, match=r"non-manifold edges .*\(0, 1\)"):
        Cage(pts, faces)


def test_inconsistent_orientation():
    with pytest.raises(CageError, match="inconsistent orientation"):
        Cage(SQUARE, [(0, 1, 2), (1, 2, 3)])


def test_non_manifold_vertex_two_fans():
    # two triangles touching only at vertex 0
    pts = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [-1, 0, 0], [-1, -1, 0]], float)
    with pytest.raises(CageError, match="non-manifold vertices.*: 0"):
        Cage(pts, [(0, 1, 2), (0, 3, 4)])


def test_non_manifold_vertex_two_closed_fans():
    # two tetrahedra glued at one vertex: every edge is fine, vertex 0 has two closed fans
    a = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
    b = -a[1:]
    pts = np.vstack([a, b])
    tet = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
    tet2 = [(0, 5, 4), (0, 4, 6), (0, 6, 5), (4, 5, 6)]
    with pytest.raises(CageError, match="non-manifold vertices.*: 0"):
        Cage(pts, tet + tet2)


@pytest.mark.parametrize("kw, words", [
    (dict(sharpness={(0, 1): -1.0}), "sharpness must be >= 0"),
    (dict(sharpness={(0, 1): float("nan")}), "sharpness must be >= 0"),
    (dict(sharpness={(0, 7): 1.0}), "not edges"),
    (dict(sharpness={(0, 3): 1.0}), r"not edges of the cage: \(0, 3\)"),
    (dict(knots={(0, 1): -0.5}), "knot intervals must be finite and >= 0"),
    (dict(knots={(0, 1): float("inf")}), "knot intervals must be finite"),
    (dict(knots={(0, 6): 1.0}), "not edges"),
    (dict(corner_sharpness={9: 1.0}), "out of range"),
    (dict(corner_sharpness={1: -2.0}), "corner sharpness must be >= 0"),
    (dict(boundary="sideways"), "unknown boundary mode"),
])
def test_bad_attributes(kw, words):
    with pytest.raises(CageError, match=words):
        Cage(CUBE_POINTS, CUBE_FACES, **kw)


def test_unused_points_dropped_with_warning_and_remap():
    pts = np.vstack([[[9, 9, 9]], CUBE_POINTS])
    faces = [tuple(v + 1 for v in f) for f in CUBE_FACES]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        c = Cage(pts, faces, sharpness={(1, 2): 2.0})
    assert any("unused" in str(w.message) and "0" in str(w.message) for w in caught)
    assert c.n_vertices == 8
    assert c.point_map.tolist() == [-1] + list(range(8))
    assert np.array_equal(c.points, CUBE_POINTS)
    assert c.sharpness == {(0, 1): 2.0}


def test_output_size_limit_is_checked_before_allocating():
    c = Cage(CUBE_POINTS, CUBE_FACES)
    set_output_limit(10_000)
    try:
        with pytest.raises(CageError, match="output size"):
            make_subdivider("catmull-clark").refine(c, 7)
        make_subdivider("catmull-clark").refine(c, 5)
    finally:
        set_output_limit(30_000_000)


def test_unknown_scheme_lists_the_available_ones():
    with pytest.raises(CageError, match="catmull-clark"):
        make_subdivider("butterfly")


def test_negative_levels():
    with pytest.raises(CageError, match="levels"):
        make_subdivider("doo-sabin").refine(Cage(CUBE_POINTS, CUBE_FACES), -1)


def test_edge_ids_and_boundary_loops():
    c = Cage(CUBE_POINTS, CUBE_FACES)
    ids = c.edge_ids([(0, 1), (1, 0), (0, 3), (0, 99)])
    assert ids[0] == ids[1] >= 0 and ids[2] == -1 and ids[3] == -1
    assert set(c.edges[ids[0]].tolist()) == {0, 1}
    assert c.n_boundary_loops == 0 and c.genus() == 0
    # an open box (cube without its top face z = 1) has one boundary loop of 4 edges
    top = [f for f in CUBE_FACES if all(v & 1 for v in f)]
    open_box = Cage(CUBE_POINTS, [f for f in CUBE_FACES if f not in top])
    assert open_box.n_boundary_loops == 1 and len(open_box.boundary_edges) == 4


@pytest.mark.parametrize("faces", [[(0, 1, 2), (0, "x", 3)], [(0, 1, 2), 5],
                                   [(0, 1, 2), (0, 1.5, 3)]])
def test_faces_that_are_not_index_sequences(faces):
    with pytest.raises(CageError, match="face 1 is not a sequence of vertex indices"):
        Cage(SQUARE, faces)
