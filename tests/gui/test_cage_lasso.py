"""The lasso's point-in-polygon test (cage_editor.inside_polygon) against matplotlib's Path."""

import unittest

import numpy as np
from hypothesis import given, settings, strategies as st
from matplotlib.path import Path

from SubdivWorkbench.gui.cage_editor import inside_polygon

coord = st.floats(-100, 100, allow_nan=False).map(lambda v: round(v, 1) + 0.05)


class TestLasso(unittest.TestCase):
    @settings(max_examples=60, deadline=None)
    @given(st.lists(st.tuples(coord, coord), min_size=3, max_size=12),
           st.lists(st.tuples(coord, coord), min_size=1, max_size=40))
    def test_matches_matplotlib(self, path, points):
        # points off the path's grid; those on an edge (a diagonal can pass through them) are
        # left out: inside or outside is a matter of convention there
        poly = np.array(path)
        pts = np.array(points) + 0.025
        pts = pts[_edge_distance(pts, poly) > 1e-9]
        if not len(pts):
            return
        ref = Path(poly, closed=False).contains_points(pts)
        # matplotlib uses the non-zero rule, the lasso even-odd: they agree on simple polygons
        # (no two non-adjacent edges cross, non-zero area), the ones compared
        if _simple(poly):
            np.testing.assert_array_equal(inside_polygon(pts, path), ref)

    def test_square_and_degenerate(self):
        sq = [(0, 0), (10, 0), (10, 10), (0, 10)]
        got = inside_polygon([(5, 5), (11, 5), (-1, -1), (9.9, 0.1)], sq)
        self.assertEqual(got.tolist(), [True, False, False, True])
        self.assertEqual(inside_polygon([(0, 0)], [(0, 0), (1, 1)]).tolist(), [False])


def _edge_distance(pts, poly):
    """Distance of each point to the closed polygon's nearest edge."""
    a, b = poly, np.roll(poly, -1, axis=0)
    ab = b - a
    t = np.einsum("pek,ek->pe", pts[:, None, :] - a[None], ab) / \
        np.maximum(np.einsum("ek,ek->e", ab, ab), 1e-300)
    near = a[None] + np.clip(t, 0.0, 1.0)[..., None] * ab[None]
    return np.linalg.norm(pts[:, None, :] - near, axis=2).min(axis=1)


def _simple(poly):
    n = len(poly)
    edges = [(poly[k], poly[(k + 1) % n]) for k in range(n)]

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    for i in range(n):
        for j in range(i + 1, n):
            if j == i + 1 or (i == 0 and j == n - 1):
                continue
            (p1, p2), (q1, q2) = edges[i], edges[j]
            if cross(p1, p2, q1) * cross(p1, p2, q2) < 0 and \
                    cross(q1, q2, p1) * cross(q1, q2, p2) < 0:
                return False
    return abs(sum(cross(poly[0], poly[k], poly[k + 1]) for k in range(1, n - 1))) > 1e-6


if __name__ == "__main__":
    unittest.main()
