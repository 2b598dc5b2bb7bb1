"""Issue 6 in the FreeCAD feature: Loop, fractional sharpness, crease method and boundary modes
reach the core and give its surfaces."""

import numpy as np

from subdiv_app_helpers import DocCase, mesh_points

import SubdivWorkbench as sw
from SubdivWorkbench.core import Cage, make_subdivider
from tests.core import shapes


def tri_grid(m, n):
    return shapes.tri_grid(m, n, lambda i, j: 0.3 * np.sin(i + 2 * j))


def quad_grid(m, n):
    pts, _ = tri_grid(m, n)
    faces = [(a * n + b, (a + 1) * n + b, (a + 1) * n + b + 1, a * n + b + 1)
             for a in range(m - 1) for b in range(n - 1)]
    return pts, faces


def core(scheme, pts, faces, levels, **options):
    return make_subdivider(scheme).refine(Cage(pts, faces, **options), levels, limit=True).points


class TestIssue6Options(DocCase):
    def test_options_are_exposed(self):
        pts, faces = quad_grid(3, 3)
        surf = sw.make_subdiv_surface(points=pts, faces=faces, levels=1, doc=self.doc)
        self.assertEqual(surf.getEnumerationsOfProperty("CreaseMethod"), ["uniform", "chaikin"])
        self.assertEqual(sorted(surf.getEnumerationsOfProperty("BoundaryMode")),
                         ["edge-and-corner", "edge-only", "none"])
        self.assertIn("loop", surf.getEnumerationsOfProperty("Scheme"))

    def test_fractional_sharpness_and_crease_method_give_the_core_surface(self):
        pts, faces = quad_grid(5, 5)
        surf = sw.make_subdiv_surface(points=pts, faces=faces, levels=3, doc=self.doc)
        sw.set_sharpness(surf, [(6, 7)], 0.4)
        sw.set_sharpness(surf, [(7, 8)], 2.7)
        self.assertTrue(surf.isValid(), surf.Status)
        sharp = {(6, 7): 0.4, (7, 8): 2.7}
        uniform = core("catmull-clark", pts, faces, 3, sharpness=sharp)
        np.testing.assert_allclose(mesh_points(surf.Mesh), uniform, atol=1e-5)
        surf.CreaseMethod = "chaikin"
        self.doc.recompute()
        chaikin = core("catmull-clark", pts, faces, 3, sharpness=sharp, crease_method="chaikin")
        self.assertGreater(np.abs(chaikin - uniform).max(), 1e-4)
        np.testing.assert_allclose(mesh_points(surf.Mesh), chaikin, atol=1e-5)

    def test_loop_on_a_triangle_cage_and_its_boundary_modes(self):
        pts, faces = tri_grid(4, 5)
        surf = sw.make_subdiv_surface(points=pts, faces=faces, scheme="loop", levels=2,
                                      doc=self.doc)
        sw.set_sharpness(surf, [(6, 7)], 2.5)
        self.assertTrue(surf.isValid(), surf.Status)
        np.testing.assert_allclose(mesh_points(surf.Mesh),
                                   core("loop", pts, faces, 2, sharpness={(6, 7): 2.5}),
                                   atol=1e-5)
        surf.BoundaryMode = "edge-and-corner"
        self.doc.recompute()
        pinned = core("loop", pts, faces, 2, sharpness={(6, 7): 2.5}, boundary="edge-and-corner")
        np.testing.assert_allclose(mesh_points(surf.Mesh), pinned, atol=1e-5)
        corner = 4                                   # (0, n-1): one face
        np.testing.assert_allclose(mesh_points(surf.Mesh)[corner], pts[corner], atol=1e-6)

    def test_loop_on_quads_is_refused_with_a_hint(self):
        pts, faces = quad_grid(3, 3)
        surf = sw.make_subdiv_surface(points=pts, faces=faces, scheme="loop", levels=1,
                                      doc=self.doc)
        self.assertFalse(surf.isValid())
        self.assertIn("catmull-clark", surf.Status)
