"""Cages from Part shapes and Meshes; the Mesh hand-over routes (validated, exact counts)."""

import unittest

import numpy as np

import FreeCAD
import Mesh
from subdiv_app_helpers import DocCase, mesh_points, signed_volume

from SubdivWorkbench.app import convert, primitives
from SubdivWorkbench.core import Cage, CageError, make_subdivider


class TestHandover(unittest.TestCase):
    def _refined(self, kind, levels, **kw):
        cage = Cage(*primitives.make(kind, **kw))
        plan = make_subdivider("catmull-clark").plan(cage, levels, limit=True)
        pos, _ = plan.apply(cage.points)
        return pos, plan.result

    def test_routes_give_the_same_mesh(self):
        pos, result = self._refined("torus", 2)
        tri = result.triangles()
        meshes = {r: convert.mesh_from_arrays(pos, tri, route=r) for r in convert.ROUTES}
        fan = convert.mesh_from_arrays(pos, tri, "bms", convert.fan_neighbours(result.topology))
        ref = meshes["lists"]
        self.assertEqual((ref.CountPoints, ref.CountFacets), (len(pos), len(tri)))
        for name, m in list(meshes.items()) + [("fan", fan)]:
            self.assertEqual((m.CountPoints, m.CountFacets), (len(pos), len(tri)), name)
            self.assertAlmostEqual(m.Volume, ref.Volume, places=3, msg=name)
            self.assertAlmostEqual(m.Area, ref.Area, places=3, msg=name)
        for m in (meshes["bms"], fan):       # same order, same neighbours as FreeCAD's own
            np.testing.assert_allclose(mesh_points(m), mesh_points(ref))
            for a, b in zip(m.Facets, ref.Facets):
                self.assertEqual(a.PointIndices, b.PointIndices)
                self.assertEqual(a.NeighbourIndices, b.NeighbourIndices)
            self.assertFalse(m.hasInvalidNeighbourhood())
            self.assertTrue(m.isSolid())

    def test_fan_neighbours_of_ngons_equal_sorted_neighbours(self):
        for kind, kw in (("cylinder", {"sides": 7}), ("plane", {"nx": 3, "ny": 2}),
                         ("cube", {"divisions": 2})):
            cage = Cage(*primitives.make(kind, **kw))
            tri = cage.triangles()
            np.testing.assert_array_equal(convert.fan_neighbours(cage.topology),
                                          convert.triangle_neighbours(tri, cage.n_vertices))

    def test_bad_arrays_raise_before_reaching_mesh(self):
        pts = np.zeros((3, 3))
        for tri in ([[0, 1, 3]], [[0, 1, -1]], [[0, 1]], [[0.0, 1.0, 2.0]]):
            with self.assertRaises(CageError):
                convert.mesh_from_arrays(pts, np.array(tri))
        with self.assertRaises(CageError):
            convert.mesh_from_arrays([[0, 0, 0], [1, 0, np.nan], [0, 1, 0]], [[0, 1, 2]])
        with self.assertRaises(CageError):
            convert.mesh_from_arrays(np.zeros((3, 2)), [[0, 1, 2]])
        with self.assertRaises(ValueError):
            convert.mesh_from_arrays(pts, [[0, 1, 2]], route="nope")

    def test_handover_packs_facets_once_for_any_points(self):
        pos, result = self._refined("torus", 2)
        tri = result.triangles()
        handover = convert.MeshHandover(tri, convert.fan_neighbours(result.topology), len(pos))
        for scale in (1.0, 2.5):
            m = handover.mesh(pos * scale)
            ref = convert.mesh_from_arrays(pos * scale, tri, route="lists")
            np.testing.assert_allclose(mesh_points(m), mesh_points(ref))
            self.assertEqual([f.PointIndices for f in m.Facets],
                             [f.PointIndices for f in ref.Facets])
            self.assertAlmostEqual(m.Volume, ref.Volume, places=3)
            self.assertTrue(m.isSolid())
        with self.assertRaises(CageError):
            handover.mesh(pos[:-1])
        bad = pos.copy()
        bad[3, 1] = np.inf
        with self.assertRaises(CageError):
            handover.mesh(bad)
        with self.assertRaises(CageError):
            convert.MeshHandover(tri, convert.fan_neighbours(result.topology)[:-1], len(pos))


class TestCagesFromObjects(DocCase):
    def test_box_gives_a_closed_outward_quad_cage(self):
        box = self.doc.addObject("Part::Box", "Box")
        box.Length, box.Width, box.Height = 4, 5, 6
        box.Placement.Base = FreeCAD.Vector(10, 0, 0)
        self.doc.recompute()
        points, faces = convert.cage_data_from_object(box)
        cage = Cage(points, faces)
        self.assertEqual((cage.n_vertices, cage.n_edges, cage.n_faces), (8, 12, 6))
        self.assertEqual(len(cage.boundary_edges), 0)
        np.testing.assert_allclose(points.min(axis=0), [10, 0, 0])
        np.testing.assert_allclose(points.max(axis=0), [14, 5, 6])
        self.assertAlmostEqual(signed_volume(points, cage.triangles()), 4 * 5 * 6)

    def test_partdesign_body(self):
        body = self.doc.addObject("PartDesign::Body", "Body")
        feat = self.doc.addObject("PartDesign::AdditiveBox", "AdditiveBox")
        body.addObject(feat)
        feat.Length = 7
        self.doc.recompute()
        points, faces = convert.cage_data_from_object(body)
        cage = Cage(points, faces)
        self.assertEqual((cage.n_vertices, cage.n_faces), (8, 6))
        self.assertAlmostEqual(signed_volume(points, cage.triangles()), 7 * 10 * 10)

    def test_draft_rectangle_is_an_open_cage(self):
        import Draft
        rect = Draft.make_rectangle(10, 5)
        self.doc.recompute()
        points, faces = convert.cage_data_from_object(rect)
        cage = Cage(points, faces)
        self.assertEqual((cage.n_vertices, cage.n_faces, len(cage.boundary_edges)), (4, 1, 4))

    def test_fused_boxes_weld_shared_points(self):
        import Part
        a = Part.makeBox(1, 1, 1)
        b = Part.makeBox(1, 1, 1, FreeCAD.Vector(0, 0, 1))
        shell = Part.makeShell([f for f in a.Faces if f.CenterOfMass.z < 0.99]
                               + [f for f in b.Faces if f.CenterOfMass.z > 1.01])
        points, faces = convert.cage_data_from_shape(shell)
        cage = Cage(points, faces)
        self.assertEqual((cage.n_vertices, cage.n_faces, len(cage.boundary_edges)), (12, 10, 0))
        self.assertEqual(cage.euler_characteristic, 2)

    def test_curved_faces_are_refused_with_their_names(self):
        cyl = self.doc.addObject("Part::Cylinder", "Cylinder")
        self.doc.recompute()
        with self.assertRaises(CageError) as ctx:
            convert.cage_data_from_object(cyl)
        self.assertIn("curved edges", str(ctx.exception))
        self.assertIn("Face1", str(ctx.exception))

    def test_mesh_feature(self):
        feat = self.doc.addObject("Mesh::Feature", "Mesh")
        feat.Mesh = Mesh.createBox(1, 2, 3)
        points, faces = convert.cage_data_from_object(feat)
        cage = Cage(points, faces)
        self.assertEqual((cage.n_vertices, cage.n_faces, cage.euler_characteristic), (8, 12, 2))

    def test_weld_numbers_points_by_first_occurrence(self):
        pts = [[0, 0, 0], [1, 0, 0], [1e-9, 0, 0], [2, 0, 0], [1, 1e-9, 0]]
        unique, index = convert.weld(pts, 1e-6)
        self.assertEqual(index.tolist(), [0, 1, 0, 2, 1])
        np.testing.assert_allclose(unique, [[0, 0, 0], [1, 0, 0], [2, 0, 0]])


if __name__ == "__main__":
    unittest.main()
