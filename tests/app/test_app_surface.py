"""SubdivSurface features in real FreeCAD documents: sources, counts, edits, failures, undo."""

import math
import unittest

import numpy as np

import FreeCAD
import Mesh
from subdiv_app_helpers import DocCase, catmull_clark_counts, mesh_points

import SubdivWorkbench as sw
from SubdivWorkbench.app import primitives
from SubdivWorkbench.core import Cage, available_schemes, make_subdivider


def core_points(points, faces, levels, **cage_options):
    cage = Cage(points, faces, **cage_options)
    return make_subdivider("catmull-clark").refine(cage, levels, limit=True).points


def soup(corners):
    """A Mesh from a triangle soup (every 3 corners a facet; FreeCAD merges equal points)."""
    return Mesh.Mesh([FreeCAD.Vector(*map(float, c)) for c in corners])


class TestFromSources(DocCase):
    def test_box_counts_match_euler_and_core(self):
        box = self.doc.addObject("Part::Box", "Box")
        surf = sw.make_subdiv_surface(source=box, levels=3, doc=self.doc)
        self.assertTrue(surf.isValid(), surf.Status)
        self.assertEqual((surf.Mesh.CountPoints, surf.Mesh.CountFacets),
                         catmull_clark_counts(8, 12, [4] * 6, 3))
        self.assertEqual(len(surf.CagePoints), 8)          # the stored cage mirrors the Source
        cage_pts = np.array([tuple(p) for p in surf.CagePoints])
        faces = np.array(surf.CageFaceIndices).reshape(-1, 4)
        np.testing.assert_allclose(mesh_points(surf.Mesh), core_points(cage_pts, faces, 3),
                                   atol=1e-4)
        self.assertIn("386 points", surf.Status)
        self.assertTrue(surf.Mesh.isSolid())
        self.assertGreater(surf.Mesh.Volume, 0)

    def test_box_resize_scales_the_surface(self):
        box = self.doc.addObject("Part::Box", "Box")
        surf = sw.make_subdiv_surface(source=box, levels=2, doc=self.doc)
        before = surf.Mesh.BoundBox
        box.Length = 20                       # x doubles; Catmull-Clark commutes with scaling
        self.doc.recompute()
        after = surf.Mesh.BoundBox
        self.assertTrue(surf.isValid(), surf.Status)
        self.assertAlmostEqual(after.XLength, 2 * before.XLength, places=4)
        self.assertAlmostEqual(after.YLength, before.YLength, places=4)
        self.assertAlmostEqual(after.XMin, 2 * before.XMin, places=4)
        self.assertEqual(surf.Proxy.plan_builds, 1)       # same topology: stencils reused

    def test_mesh_source_of_triangles(self):
        src = self.doc.addObject("Mesh::Feature", "Tet")
        src.Mesh = soup([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 0], [0, 0, 1], [1, 0, 0],
                         [0, 0, 0], [0, 1, 0], [0, 0, 1], [1, 0, 0], [0, 0, 1], [0, 1, 0]])
        surf = sw.make_subdiv_surface(source=src, levels=2, doc=self.doc)
        self.assertTrue(surf.isValid(), surf.Status)
        self.assertEqual((surf.Mesh.CountPoints, surf.Mesh.CountFacets),
                         catmull_clark_counts(4, 6, [3] * 4, 2))
        if "loop" in available_schemes():     # Loop: V' = V + E, E' = 2E + 3F, F' = 4F
            surf.Scheme = "loop"
            self.doc.recompute()
            self.assertTrue(surf.isValid(), surf.Status)
            self.assertEqual((surf.Mesh.CountPoints, surf.Mesh.CountFacets), (4 + 6 + 24, 64))

    def test_surface_on_a_surface(self):
        base = sw.make_cage_primitive("cube", doc=self.doc, levels=1)
        top = sw.make_subdiv_surface(source=base, levels=1, doc=self.doc)
        self.assertTrue(top.isValid(), top.Status)
        # the base's output (26 points, 24 quads) is the cage of the top
        self.assertEqual(len(top.CagePoints), 26)
        self.assertEqual(top.Mesh.CountPoints, catmull_clark_counts(26, 48, [4] * 24, 1)[0])

    def test_primitives(self):
        for kind, params, counts in (
                ("cube", {}, catmull_clark_counts(8, 12, [4] * 6, 2)),
                ("cylinder", {"sides": 6}, catmull_clark_counts(12, 18, [4] * 6 + [6, 6], 2)),
                ("torus", {"sides": 6, "rings": 3}, catmull_clark_counts(18, 36, [4] * 18, 2)),
                ("plane", {"nx": 3, "ny": 2}, None)):
            obj = sw.make_cage_primitive(kind, doc=self.doc, levels=2, **params)
            self.assertTrue(obj.isValid(), obj.Status)
            if counts:
                self.assertEqual((obj.Mesh.CountPoints, obj.Mesh.CountFacets), counts, kind)
        plane = obj
        # open grid: faces 4^2 * 6, points (4 * 3 + 1) * (4 * 2 + 1)
        self.assertEqual((plane.Mesh.CountPoints, plane.Mesh.CountFacets), (13 * 9, 2 * 96))


class TestEdits(DocCase):
    def setUp(self):
        super().setUp()
        self.points, self.faces = primitives.cube(10)
        self.surf = sw.make_subdiv_surface(points=self.points, faces=self.faces, levels=2,
                                           doc=self.doc)

    def test_point_edit_reuses_the_plan_and_matches_the_core(self):
        moved = self.points.copy()
        moved[6] += [3, 2, 1]
        sw.set_cage_points(self.surf, moved)
        self.assertEqual(self.surf.Proxy.plan_builds, 1)
        self.assertIn("stencils reused", self.surf.Status)
        np.testing.assert_allclose(mesh_points(self.surf.Mesh),
                                   core_points(moved, self.faces, 2), atol=1e-4)

    def test_levels_and_scheme(self):
        self.surf.Levels = 3
        self.doc.recompute()
        self.assertEqual(self.surf.Mesh.CountFacets, catmull_clark_counts(8, 12, [4] * 6, 3)[1])
        self.assertEqual(self.surf.Proxy.plan_builds, 2)
        self.assertEqual(list(self.surf.getEnumerationsOfProperty("Scheme")), available_schemes())
        for scheme in available_schemes():
            self.surf.Scheme = scheme
            self.doc.recompute()
            if scheme == "loop":              # the quad cube is no triangle cage
                self.assertFalse(self.surf.isValid())
                self.assertIn("triangle", self.surf.Status)
                continue
            self.assertTrue(self.surf.isValid(), f"{scheme}: {self.surf.Status}")
            self.assertIn(scheme, self.surf.Status)

    def test_sharpness_changes_the_surface_and_inf_is_a_crease(self):
        smooth = mesh_points(self.surf.Mesh)
        edges = [tuple(e) for e in sw.cage_edges(self.surf).tolist() if 0 in e]
        self.assertEqual(len(edges), 3)
        sw.set_sharpness(self.surf, edges, math.inf)
        self.assertTrue(self.surf.isValid(), self.surf.Status)
        self.assertEqual(set(self.surf.Sharpness.values()), {"inf"})
        sharp = mesh_points(self.surf.Mesh)
        self.assertGreater(np.abs(sharp - smooth).max(), 0.1)
        np.testing.assert_allclose(sharp, core_points(self.points, self.faces, 2,
                                                      sharpness={e: math.inf for e in edges}),
                                   atol=1e-4)
        # three infinitely sharp edges make a corner: the cage point is interpolated
        self.assertLess(np.linalg.norm(sharp - self.points[0], axis=1).min(), 1e-4)
        self.assertGreater(np.linalg.norm(smooth - self.points[0], axis=1).min(), 0.5)
        sw.set_sharpness(self.surf, edges, None)
        np.testing.assert_allclose(mesh_points(self.surf.Mesh), smooth, atol=1e-6)

    def test_knot_spacings_are_kept_by_edge(self):
        sw.set_knot_spacing(self.surf, [(0, 1), (2, 3)], 0.5)
        self.assertEqual(dict(self.surf.KnotSpacings),
                         {"0-1": "0.5", "1-0": "0.5", "2-3": "0.5", "3-2": "0.5"})
        self.assertTrue(self.surf.isValid(), self.surf.Status)
        self.assertEqual(self.surf.Proxy.plan_builds, 2)      # spacings are part of the plan
        if "nurss-cubic" in available_schemes():
            before = mesh_points(self.surf.Mesh)
            self.surf.Scheme = "nurss-cubic"
            self.doc.recompute()
            uniform = Cage(self.points, self.faces)
            ref = make_subdivider("nurss-cubic").refine(uniform, 2, limit=True).points
            self.assertGreater(np.abs(mesh_points(self.surf.Mesh) - ref).max(), 1e-3)
            del before
        sw.set_knot_spacing(self.surf, [(0, 1)], 0.25, directed=True)
        self.assertEqual(self.surf.KnotSpacings["0-1"], "0.25")
        self.assertEqual(self.surf.KnotSpacings["1-0"], "0.5")

    def test_cage_edit_keeps_values_on_edges_that_remain(self):
        sw.set_sharpness(self.surf, [(0, 1), (4, 5)], 2.0)
        # new topology: face 0 (0, 1, 2, 3) split into two triangles; the edges survive,
        # a key that is no edge is removed with a note
        faces = [f for f in self.faces]
        quad = faces[0]
        faces[0:1] = [(quad[0], quad[1], quad[2]), (quad[0], quad[2], quad[3])]
        # set_sharpness refuses a pair that is not an edge (issue 13): a stale key as a file
        # from an older cage would have it
        self.surf.Sharpness = dict(self.surf.Sharpness, **{"5-100": "1.0"})
        sw.set_cage(self.surf, self.points, faces)
        self.assertTrue(self.surf.isValid(), self.surf.Status)
        self.assertEqual(dict(self.surf.Sharpness), {"0-1": "2.0", "4-5": "2.0"})
        self.assertIn("no longer in the cage", self.surf.Status)
        self.assertNotIn("Touched", self.surf.State)

    def test_bad_values_make_the_object_invalid_with_a_reason(self):
        good = mesh_points(self.surf.Mesh)
        self.surf.Sharpness = {"0-1": "very"}
        self.doc.recompute()
        self.assertFalse(self.surf.isValid())
        self.assertIn("Invalid", self.surf.State)
        self.assertIn("not a number", self.surf.Status)
        np.testing.assert_allclose(mesh_points(self.surf.Mesh), good)   # previous mesh kept
        self.surf.Sharpness = {}
        self.doc.recompute()
        self.assertTrue(self.surf.isValid(), self.surf.Status)

    def test_output_size_guard(self):
        self.surf.Levels = 12
        self.doc.recompute()
        self.assertFalse(self.surf.isValid())
        self.assertIn("output size", self.surf.Status)
        self.assertEqual(self.surf.Mesh.CountPoints, catmull_clark_counts(8, 12, [4] * 6, 2)[0])

    def test_undo_redo(self):
        self.doc.UndoMode = 1
        self.doc.openTransaction("levels")
        self.surf.Levels = 3
        self.doc.commitTransaction()
        self.doc.recompute()
        three = self.surf.Mesh.CountFacets
        self.doc.undo()
        self.doc.recompute()
        self.assertEqual(self.surf.Levels, 2)
        self.assertEqual(self.surf.Mesh.CountFacets, catmull_clark_counts(8, 12, [4] * 6, 2)[1])
        self.doc.redo()
        self.doc.recompute()
        self.assertEqual((self.surf.Levels, self.surf.Mesh.CountFacets), (3, three))


class TestBadCage(DocCase):
    def test_non_manifold_mesh_source_keeps_the_old_mesh(self):
        src = self.doc.addObject("Mesh::Feature", "Src")
        src.Mesh = Mesh.createBox(1, 1, 1)
        surf = sw.make_subdiv_surface(source=src, levels=1, doc=self.doc)
        self.assertTrue(surf.isValid(), surf.Status)
        old = (surf.Mesh.CountPoints, surf.Mesh.CountFacets)
        fin = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 0, 0], [0, 0, 0], [0, -1, 0],
               [0, 0, 0], [1, 0, 0], [0, 0, 1]]                  # three facets on one edge
        src.Mesh = soup(fin)
        src.touch()        # assigning a Mesh::Feature's Mesh does not touch it (FreeCAD 0.20)
        self.doc.recompute()
        self.assertFalse(surf.isValid())
        self.assertIn("Invalid", surf.State)
        self.assertIn("non-manifold", surf.Status)
        self.assertEqual((surf.Mesh.CountPoints, surf.Mesh.CountFacets), old)

    def test_broken_stored_cage(self):
        pts, faces = primitives.cube()
        surf = sw.make_subdiv_surface(points=pts, faces=faces, levels=1, doc=self.doc)
        surf.CageFaceSizes = [4, 4, 4]
        self.doc.recompute()
        self.assertFalse(surf.isValid())
        self.assertIn("add up to 12", surf.Status)
        surf.CageFaceSizes = [4] * 6
        surf.CageFaceIndices = [0, 1, 2, 99] + list(surf.CageFaceIndices)[4:]
        self.doc.recompute()
        self.assertIn("out of range", surf.Status)


if __name__ == "__main__":
    unittest.main()
