"""Hole faces and boundary mode "none" leave faces out of the Mesh (issue 6); corner sharpness
per cage vertex (CornerSharpness, ``sw.set_corner_sharpness``) changes the surface, follows cage
edits and survives save / reopen."""

import os
import tempfile

import numpy as np

import FreeCAD
from subdiv_app_helpers import DocCase, catmull_clark_counts, mesh_points

import SubdivWorkbench as sw
from SubdivWorkbench.app import convert, primitives
from SubdivWorkbench.core import Cage, CageError, make_subdivider


def facets(mesh):
    return np.array([f.PointIndices for f in mesh.Facets], dtype=np.int64).reshape(-1, 3)


def neighbours(mesh):
    """FreeCAD's facet neighbours, 0xFFFFFFFF where none (as :mod:`convert` writes them).

    "None" reads back as 2**64 - 1 on FreeCAD 0.20.2 and as -1 on 1.0: anything outside
    ``0 .. CountFacets - 1`` is no neighbour."""
    nb = np.array([[int(v) for v in f.NeighbourIndices] for f in mesh.Facets],
                  dtype=object).reshape(-1, 3)
    none = (nb < 0) | (nb >= mesh.CountFacets)
    return np.where(none, 0xFFFFFFFF, nb).astype(np.int64)


def quad_grid(m, n):
    """(m x n) quads on a wavy sheet: (m + 1)(n + 1) points."""
    i, j = np.meshgrid(np.arange(m + 1, dtype=float), np.arange(n + 1, dtype=float),
                       indexing="ij")
    pts = np.stack([i, j, 0.2 * np.sin(i + 2 * j)], -1).reshape(-1, 3)
    w = n + 1
    faces = [(a * w + b, (a + 1) * w + b, (a + 1) * w + b + 1, a * w + b + 1)
             for a in range(m) for b in range(n)]
    return pts, faces


class TestHolesInTheMesh(DocCase):
    def check_consistent(self, surf, n_points):
        """Points as the core's, every facet neighbour in range and the facet's real neighbour."""
        mesh = surf.Mesh
        self.assertEqual(mesh.CountPoints, n_points)
        tri = facets(mesh)
        np.testing.assert_array_equal(neighbours(mesh),
                                      convert.triangle_neighbours(tri, n_points))

    def test_hole_face_drops_its_triangles_and_keeps_the_rest(self):
        pts, faces = primitives.make("cube")
        levels = 2
        full = sw.make_subdiv_surface(points=pts, faces=faces, levels=levels, doc=self.doc)
        holed = sw.make_subdiv_surface(points=pts, faces=faces, levels=levels, doc=self.doc,
                                       name="Holed")
        sw.set_holes(holed, [0])
        self.assertTrue(holed.isValid(), holed.Status)
        cage = Cage(pts, faces)
        n_points, n_tri = catmull_clark_counts(cage.n_vertices, cage.n_edges,
                                               cage.face_sizes.tolist(), levels)
        self.assertEqual((full.Mesh.CountPoints, full.Mesh.CountFacets), (n_points, n_tri))
        per_face = 2 * 4 ** levels                  # a quad: 4^levels quads, two triangles each
        self.assertEqual(holed.Mesh.CountFacets, n_tri - per_face)
        self.assertIn("hole faces left out", holed.Status)
        # the rest unchanged: the same points, the other facets in the same order
        np.testing.assert_allclose(mesh_points(holed.Mesh), mesh_points(full.Mesh), atol=1e-6)
        core = make_subdivider("catmull-clark").plan(Cage(pts, faces, holes=[0]), levels, True)
        keep = np.repeat(~core.result.face_holes, 2)
        np.testing.assert_array_equal(facets(holed.Mesh), facets(full.Mesh)[keep])
        self.check_consistent(holed, n_points)
        self.assertFalse(holed.Mesh.isSolid())       # a cube with a hole is open
        # shown again
        sw.set_holes(holed, [0], hole=False)
        self.assertEqual(holed.Mesh.CountFacets, n_tri)

    def test_every_face_a_hole_gives_an_empty_mesh_without_a_crash(self):
        pts, faces = primitives.make("cube")
        surf = sw.make_subdiv_surface(points=pts, faces=faces, levels=1, doc=self.doc)
        sw.set_holes(surf, range(6))
        self.assertTrue(surf.isValid(), surf.Status)
        self.assertEqual(surf.Mesh.CountFacets, 0)
        self.assertEqual(surf.Mesh.CountPoints, 26)

    def test_boundary_mode_none_leaves_out_the_boundary_ring(self):
        m, n, levels = 5, 4, 2
        pts, faces = quad_grid(m, n)
        surf = sw.make_subdiv_surface(points=pts, faces=faces, levels=levels, doc=self.doc)
        self.assertTrue(surf.isValid(), surf.Status)
        edge_only = surf.Mesh.CountFacets
        cage = Cage(pts, faces)
        n_points, n_tri = catmull_clark_counts(cage.n_vertices, cage.n_edges,
                                               cage.face_sizes.tolist(), levels)
        self.assertEqual(edge_only, n_tri)
        surf.BoundaryMode = "none"
        self.doc.recompute()
        self.assertTrue(surf.isValid(), surf.Status)
        # OpenSubdiv's VTX_BOUNDARY_NONE: faces at a boundary vertex are holes, with their children
        self.assertEqual(surf.Mesh.CountFacets, 2 * (m - 2) * (n - 2) * 4 ** levels)
        self.check_consistent(surf, n_points)
        core = make_subdivider("catmull-clark").refine(Cage(pts, faces, boundary="none"),
                                                       levels, limit=True)
        np.testing.assert_allclose(mesh_points(surf.Mesh), core.points, atol=1e-5)
        # level 0 too (the rule applies to the cage itself)
        surf.Levels = 0
        self.doc.recompute()
        self.assertEqual(surf.Mesh.CountFacets, 2 * (m - 2) * (n - 2))
        self.assertEqual(surf.Mesh.CountPoints, len(pts))

    def test_loop_holes(self):
        pts, faces = primitives.make("cube")
        tri = Cage(pts, faces).triangles()
        surf = sw.make_subdiv_surface(points=pts, faces=tri, scheme="loop", levels=2,
                                      doc=self.doc)
        sw.set_holes(surf, [3, 7])
        self.assertTrue(surf.isValid(), surf.Status)
        self.assertEqual(surf.Mesh.CountFacets, (12 - 2) * 4 ** 2)
        self.check_consistent(surf, surf.Mesh.CountPoints)

    def test_stale_hole_faces_are_removed_with_a_note(self):
        pts, faces = quad_grid(3, 3)
        surf = sw.make_subdiv_surface(points=pts, faces=faces, levels=1, doc=self.doc)
        sw.set_holes(surf, [1, 8])
        sw.set_cage(surf, pts, faces[:5])
        self.assertTrue(surf.isValid(), surf.Status)
        self.assertEqual(list(surf.HoleFaces), [1])
        self.assertIn("HoleFaces", surf.Status)


class TestCornerSharpness(DocCase):
    def test_corner_sharpness_changes_the_surface_as_the_core(self):
        pts, faces = primitives.make("cube")
        surf = sw.make_subdiv_surface(points=pts, faces=faces, levels=3, doc=self.doc)
        smooth = mesh_points(surf.Mesh)
        sw.set_corner_sharpness(surf, [0], float("inf"))
        self.assertTrue(surf.isValid(), surf.Status)
        self.assertEqual(dict(surf.CornerSharpness), {"0": "inf"})
        sharp = mesh_points(surf.Mesh)
        self.assertGreater(np.abs(sharp - smooth).max(), 1e-3)
        np.testing.assert_allclose(sharp[0], pts[0], atol=1e-6)     # a sharp corner interpolates
        core = make_subdivider("catmull-clark").refine(
            Cage(pts, faces, corner_sharpness={0: np.inf}), 3, limit=True)
        np.testing.assert_allclose(sharp, core.points, atol=1e-5)
        sw.set_corner_sharpness(surf, [0], 1.5)                     # semi-sharp, as the core
        core = make_subdivider("catmull-clark").refine(
            Cage(pts, faces, corner_sharpness={0: 1.5}), 3, limit=True)
        np.testing.assert_allclose(mesh_points(surf.Mesh), core.points, atol=1e-5)
        sw.set_corner_sharpness(surf, "0", None)
        self.assertEqual(dict(surf.CornerSharpness), {})
        np.testing.assert_allclose(mesh_points(surf.Mesh), smooth, atol=1e-6)

    def test_kept_across_cage_edits_while_the_vertex_exists(self):
        pts, faces = quad_grid(3, 3)                  # 16 points
        surf = sw.make_subdiv_surface(points=pts, faces=faces, levels=1, doc=self.doc)
        sw.set_corner_sharpness(surf, [5, 15], 2.0)
        sw.set_cage(surf, pts + 0.1, faces)           # same topology: both kept
        self.assertEqual(dict(surf.CornerSharpness), {"5": "2.0", "15": "2.0"})
        sw.set_cage(surf, pts[:12], [f for f in faces if max(f) < 12])    # vertex 15 is gone
        self.assertTrue(surf.isValid(), surf.Status)
        self.assertEqual(dict(surf.CornerSharpness), {"5": "2.0"})
        self.assertIn("CornerSharpness", surf.Status)

    def test_bad_values_give_an_invalid_object_with_a_reason(self):
        pts, faces = primitives.make("cube")
        surf = sw.make_subdiv_surface(points=pts, faces=faces, levels=1, doc=self.doc)
        before = surf.Mesh.CountFacets
        surf.CornerSharpness = {"x": "1"}
        self.doc.recompute()
        self.assertFalse(surf.isValid())
        self.assertIn("vertex key", surf.Status)
        self.assertEqual(surf.Mesh.CountFacets, before)             # the old mesh is kept
        surf.CornerSharpness = {"1": "lots"}
        self.doc.recompute()
        self.assertFalse(surf.isValid())
        self.assertIn("not a number", surf.Status)
        with self.assertRaises(CageError):
            sw.set_corner_sharpness(surf, [1], -2.0)

    def test_corner_sharpness_and_holes_survive_save_and_reopen(self):
        pts, faces = primitives.make("cube")
        surf = sw.make_subdiv_surface(points=pts, faces=faces, levels=2, doc=self.doc)
        sw.set_corner_sharpness(surf, [0, 6], float("inf"), recompute=False)
        sw.set_corner_sharpness(surf, [3], 0.75, recompute=False)
        sw.set_holes(surf, [2])
        self.assertTrue(surf.isValid(), surf.Status)
        corners, points, tri = dict(surf.CornerSharpness), mesh_points(surf.Mesh), \
            facets(surf.Mesh)
        path = os.path.join(tempfile.mkdtemp(prefix="subdiv-corner-"), "corner.FCStd")
        self.doc.saveAs(path)
        FreeCAD.closeDocument(self.doc.Name)
        self.doc = FreeCAD.openDocument(path)
        obj = self.doc.getObject("SubdivSurface")
        self.assertEqual(dict(obj.CornerSharpness), corners)
        self.assertEqual(list(obj.HoleFaces), [2])
        np.testing.assert_array_equal(mesh_points(obj.Mesh), points)
        np.testing.assert_array_equal(facets(obj.Mesh), tri)
        obj.touch()
        self.doc.recompute()
        self.assertTrue(obj.isValid(), obj.Status)
        np.testing.assert_allclose(mesh_points(obj.Mesh), points, atol=1e-6)
        np.testing.assert_array_equal(facets(obj.Mesh), tri)
