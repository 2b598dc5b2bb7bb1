"""app/live.py: the live-drag preview of a SubdivSurface (positions from the cached plan, the
preview level cap from the preference), checked against the core refining the moved cage."""

import numpy as np

import FreeCAD
from subdiv_app_helpers import DocCase, catmull_clark_counts, mesh_points

import SubdivWorkbench as sw
from SubdivWorkbench.app import live, primitives
from SubdivWorkbench.core import Cage, make_subdivider

PARAMS = "User parameter:BaseApp/Preferences/Mod/SubdivWorkbench"


def core_points(points, faces, levels):
    return make_subdivider("catmull-clark").refine(Cage(points, faces), levels, limit=True).points


class TestLivePreview(DocCase):
    def setUp(self):
        super().setUp()
        self.points, self.faces = primitives.make("cube", size=10.0, divisions=1)
        self.surf = sw.make_cage_primitive("cube", doc=self.doc, levels=3, size=10.0)
        self.assertTrue(self.surf.isValid(), self.surf.Status)

    def tearDown(self):
        FreeCAD.ParamGet(PARAMS).RemInt("PreviewLevel")
        super().tearDown()

    def moved(self):
        pts = np.array(self.points, dtype=float)
        pts[[0, 6]] += (1.5, -0.5, 2.0)
        return pts

    def test_full_level_positions_match_the_core_on_the_moved_cage(self):
        preview = live.LivePreview(self.surf, cap=None)
        self.assertTrue(preview.full)
        builds = self.surf.Proxy.plan_builds
        np.testing.assert_allclose(preview.positions(self.moved()),
                                   core_points(self.moved(), self.faces, 3), atol=1e-9)
        self.assertEqual(self.surf.Proxy.plan_builds, builds)     # the surface's plan reused
        # nothing in the document moved
        np.testing.assert_allclose(np.array([tuple(p) for p in self.surf.CagePoints]),
                                   self.points)

    def test_cap_previews_fewer_levels(self):
        preview = live.LivePreview(self.surf, cap=1)
        self.assertEqual((preview.level, preview.full), (1, False))
        np.testing.assert_allclose(preview.positions(self.moved()),
                                   core_points(self.moved(), self.faces, 1), atol=1e-9)
        mesh = preview.mesh(self.moved())
        self.assertEqual((mesh.CountPoints, mesh.CountFacets),
                         catmull_clark_counts(8, 12, [4] * 6, 1))
        np.testing.assert_allclose(mesh_points(mesh), core_points(self.moved(), self.faces, 1),
                                   atol=1e-4)                       # float32 in the Mesh

    def test_preference(self):
        params = FreeCAD.ParamGet(PARAMS)
        self.assertEqual(live.preview_level(), live.DEFAULT_PREVIEW_LEVEL)
        params.SetInt("PreviewLevel", 1)
        self.assertEqual(live.LivePreview(self.surf).level, 1)
        params.SetInt("PreviewLevel", 5)                # above Levels: the full level
        self.assertTrue(live.LivePreview(self.surf).full)
        params.SetInt("PreviewLevel", -1)               # negative: no cap
        self.assertIsNone(live.preview_level())
        self.assertEqual(live.LivePreview(self.surf).level, 3)

    def test_wrong_point_count_is_refused(self):
        preview = live.LivePreview(self.surf, cap=None)
        with self.assertRaisesRegex(ValueError, "expected 8 cage points"):
            preview.positions(np.zeros((7, 3)))


class TestDragMesh(DocCase):
    """live.DragMesh: the meshes of one drag (a few cage points moved by one delta), written
    point by point when the drag moves few surface points; checked against the core refining
    the moved cage, with the surface's placement applied."""

    def setUp(self):
        super().setUp()
        self.points, self.faces = primitives.make("cube", size=10.0, divisions=4)
        self.surf = sw.make_cage_primitive("cube", doc=self.doc, levels=3, size=10.0,
                                           divisions=4)
        self.assertTrue(self.surf.isValid(), self.surf.Status)
        self.place = FreeCAD.Placement(FreeCAD.Vector(5, -2, 1),
                                       FreeCAD.Rotation(FreeCAD.Vector(1, 2, 3), 40))

    def placed(self, pts):
        return np.array([tuple(self.place.multVec(FreeCAD.Vector(*p))) for p in pts])

    def check(self, ids, deltas, partial):
        preview = live.LivePreview(self.surf, cap=None)
        drag = live.DragMesh(preview, self.points, ids, self.place)
        self.assertEqual(drag.partial, partial)
        meshes = []
        for delta in deltas:
            mesh = drag.mesh(delta)
            meshes.append(mesh)
            moved = np.array(self.points, dtype=float)
            moved[ids] += delta
            want = core_points(moved, self.faces, 3)
            np.testing.assert_allclose(drag.positions(delta), want, atol=1e-9)
            np.testing.assert_allclose(mesh_points(mesh), self.placed(want), atol=1e-4)
            self.assertEqual(mesh.CountFacets, len(preview.triangles))
            self.surf.Mesh = mesh                      # as the editor hands it over
            np.testing.assert_allclose(mesh_points(self.surf.Mesh), self.placed(want),
                                       atol=1e-4)
        # partial: one mesh written in place (the surface's Mesh property copies it)
        self.assertEqual(len({id(m) for m in meshes}) == 1, partial)
        return drag

    def test_one_vertex_writes_only_the_points_it_moves(self):
        drag = self.check([0], [(1.0, 0.0, 0.0), (0.5, -2.0, 0.25), (0.0, 0.0, 0.0)], True)
        self.assertLess(len(drag.rows), 0.2 * len(drag.base))
        # the rows are exactly the surface points that move (an independent count: the core's
        # points of a cage with the vertex moved, compared with the unmoved cage)
        moved = np.array(self.points, dtype=float)
        moved[0] += (1.0, 1.0, 1.0)
        changed = np.flatnonzero(np.abs(core_points(moved, self.faces, 3)
                                        - core_points(self.points, self.faces, 3)).max(axis=1)
                                 > 1e-12)
        np.testing.assert_array_equal(drag.rows, changed)

    def test_many_points_take_the_whole_mesh(self):
        self.check(list(range(0, len(self.points), 2)), [(0.0, 0.0, 1.5), (1.0, 1.0, 1.0)], False)
