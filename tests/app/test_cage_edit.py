"""Cage edits from the macro API on real documents (app/cage_edit.py): counts, one undo step each
that restores the previous cage exactly, values kept on their edges (checked by the 3-D points they
join), refusals that leave the document unchanged, Source detaching, cage files with tags."""

import os
import tempfile

import numpy as np

import FreeCAD
from subdiv_app_helpers import DocCase, catmull_clark_counts, mesh_points

import SubdivWorkbench as sw
from SubdivWorkbench.core import Cage, CageError
from SubdivWorkbench.core import io as cage_io

# unit cube, vertex 4x + 2y + z, counter-clockwise from outside
POINTS = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
FACES = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]


def stored(surf):
    pts = np.array([tuple(p) for p in surf.CagePoints], float).reshape(-1, 3)
    sizes = list(surf.CageFaceSizes)
    flat = list(surf.CageFaceIndices)
    faces, k = [], 0
    for s in sizes:
        faces.append(tuple(flat[k:k + s]))
        k += s
    return pts, faces


def cage_counts(surf):
    pts, faces = stored(surf)
    edges = {frozenset((f[k], f[(k + 1) % len(f)])) for f in faces for k in range(len(f))}
    return len(pts), len(edges), len(faces)


def sharp_by_points(surf):
    """{frozenset of the two 3-D points: value} of the stored Sharpness."""
    pts, _ = stored(surf)
    out = {}
    for key, value in dict(surf.Sharpness).items():
        i, j = (int(v) for v in key.split("-"))
        out[frozenset((tuple(pts[i]), tuple(pts[j])))] = float(value)
    return out


def snapshot(surf):
    return (stored(surf)[0].tolist(), stored(surf)[1], dict(surf.Sharpness),
            dict(surf.KnotSpacings), dict(surf.CornerSharpness), list(surf.HoleFaces))


class EditCase(DocCase):
    def setUp(self):
        super().setUp()
        self.doc.UndoMode = 1
        self.surf = sw.make_subdiv_surface(points=POINTS, faces=FACES, levels=1, doc=self.doc)
        sw.set_sharpness(self.surf, [(0, 1)], 2.0)
        sw.set_corner_sharpness(self.surf, [7], 3.0)
        self.assertTrue(self.surf.isValid(), self.surf.Status)

    def check_mesh(self):
        self.assertTrue(self.surf.isValid(), self.surf.Status)
        pts, faces = stored(self.surf)
        c = Cage(pts, faces)
        n_points, n_tri = catmull_clark_counts(c.n_vertices, c.n_edges,
                                               c.face_sizes.tolist(), 1)
        self.assertEqual((self.surf.Mesh.CountPoints, self.surf.Mesh.CountFacets),
                         (n_points, n_tri))

    def check_undo(self, before, after):
        """One undo step back to ``before`` exactly, redo to ``after``."""
        self.doc.undo()
        self.doc.recompute()
        self.assertEqual(snapshot(self.surf), before)
        self.check_mesh()
        self.doc.redo()
        self.doc.recompute()
        self.assertEqual(snapshot(self.surf), after)


class TestReshape(EditCase):
    def test_extrude(self):
        before = snapshot(self.surf)
        steps = len(self.doc.UndoNames)
        edit = sw.extrude_faces(self.surf, [0], 0.5)
        self.assertEqual(len(self.doc.UndoNames), steps + 1)
        self.assertEqual(cage_counts(self.surf), (12, 20, 10))
        self.check_mesh()
        pts, faces = stored(self.surf)
        np.testing.assert_allclose(pts[list(faces[0])][:, 0], -0.5)      # face 0 lies at x = 0
        self.assertEqual(edit.new_faces.tolist(), [0])
        # the crease still joins (0, 0, 0) and (0, 0, 1); the corner stays at (1, 1, 1)
        self.assertEqual(sharp_by_points(self.surf),
                         {frozenset({(0.0, 0.0, 0.0), (0.0, 0.0, 1.0)}): 2.0})
        (corner, value), = dict(self.surf.CornerSharpness).items()
        self.assertEqual((tuple(pts[int(corner)]), float(value)), ((1.0, 1.0, 1.0), 3.0))
        self.check_undo(before, snapshot(self.surf))

    def test_loop_cut_splits_the_crease(self):
        before = snapshot(self.surf)
        sw.loop_cut(self.surf, (0, 1), t=0.25)
        self.assertEqual(cage_counts(self.surf), (12, 20, 10))
        self.check_mesh()
        self.assertEqual(sharp_by_points(self.surf), {
            frozenset({(0.0, 0.0, 0.0), (0.0, 0.0, 0.25)}): 2.0,
            frozenset({(0.0, 0.0, 0.25), (0.0, 0.0, 1.0)}): 2.0})
        self.check_undo(before, snapshot(self.surf))

    def test_inset_split_delete_merge(self):
        sw.inset_faces(self.surf, [1], 0.1)
        self.assertEqual(cage_counts(self.surf), (12, 20, 10))
        self.check_mesh()
        sw.split_edge(self.surf, (0, 1))
        self.assertEqual(cage_counts(self.surf), (13, 21, 10))
        self.check_mesh()
        sw.delete_faces(self.surf, [1])          # the inset's inner face: a square hole
        self.assertEqual(cage_counts(self.surf), (13, 21, 9))
        self.check_mesh()
        pts, _ = stored(self.surf)
        sw.merge_vertices(self.surf, 0, 12)      # 12: the split point on the crease
        self.assertEqual(cage_counts(self.surf), (12, 20, 9))
        self.check_mesh()
        # the crease half (0,0,0)-(0,0,.5) collapsed; the other half now starts at the merge
        self.assertEqual(sharp_by_points(self.surf),
                         {frozenset({(0.0, 0.0, 0.25), (0.0, 0.0, 1.0)}): 2.0})
        self.assertGreaterEqual(len(self.doc.UndoNames), 4)

    def test_an_edited_cage_survives_save_and_reopen(self):
        sw.extrude_faces(self.surf, [0], 0.5)
        sw.loop_cut(self.surf, (0, 1), t=0.25)
        before, mesh = snapshot(self.surf), mesh_points(self.surf.Mesh)
        path = os.path.join(tempfile.mkdtemp(prefix="subdiv-cage-edit-"), "edited.FCStd")
        self.doc.saveAs(path)
        FreeCAD.closeDocument(self.doc.Name)
        self.doc = FreeCAD.openDocument(path)
        self.surf = self.doc.getObject("SubdivSurface")
        self.doc.recompute()
        self.assertTrue(self.surf.isValid(), self.surf.Status)
        self.assertEqual(snapshot(self.surf), before)
        np.testing.assert_allclose(mesh_points(self.surf.Mesh), mesh, atol=1e-5)
        n = len(before[0])
        sw.split_edge(self.surf, (0, 2))                      # still editable after reopening
        self.assertEqual(cage_counts(self.surf)[0], n + 1)

    def test_a_document_without_undo_is_left_without_an_open_transaction(self):
        self.doc.UndoMode = 0
        sw.extrude_faces(self.surf, [0], 0.5)
        self.assertIsNone(FreeCAD.getActiveTransaction())
        self.assertEqual(cage_counts(self.surf), (12, 20, 10))

    def test_individual_extrude(self):
        sw.extrude_faces(self.surf, [0, 2], 0.5, individual=True)
        self.assertEqual(cage_counts(self.surf), (16, 28, 14))
        self.check_mesh()

    def test_refusal_changes_nothing(self):
        before = snapshot(self.surf)
        steps = len(self.doc.UndoNames)
        mesh = mesh_points(self.surf.Mesh)
        for call, text in ((lambda: sw.extrude_faces(self.surf, range(6), 1.0), "no boundary"),
                           (lambda: sw.loop_cut(self.surf, (0, 7)), "not an edge"),
                           (lambda: sw.merge_vertices(self.surf, 0, 3), "repeat a vertex"),
                           (lambda: sw.delete_faces(self.surf, range(6)), "empty"),
                           (lambda: sw.move_cage_points(self.surf, [99], delta=(1, 0, 0)),
                            "out of range")):
            with self.assertRaises(CageError) as ctx:
                call()
            self.assertIn(text, str(ctx.exception))
            self.assertEqual(snapshot(self.surf), before)
            self.assertEqual(len(self.doc.UndoNames), steps)
            self.assertTrue(self.surf.isValid(), self.surf.Status)
        np.testing.assert_array_equal(mesh_points(self.surf.Mesh), mesh)

    def test_a_failed_recompute_is_rolled_back(self):
        before = snapshot(self.surf)
        self.surf.Levels = 6              # 10 faces at level 6 is fine; make the edit too big
        self.doc.recompute()
        from SubdivWorkbench.app import preferences    # the workbench's output limit
        try:
            preferences.set("OutputPointLimit", self.surf.Mesh.CountPoints + 10)
            with self.assertRaises(CageError) as ctx:
                sw.extrude_faces(self.surf, [0], 1.0)
            self.assertIn("output size", str(ctx.exception))
        finally:
            preferences.reset("OutputPointLimit")
        self.assertEqual(snapshot(self.surf), before)
        self.assertTrue(self.surf.isValid(), self.surf.Status)

    def test_inside_an_open_transaction_it_joins_it(self):
        steps = len(self.doc.UndoNames)
        self.doc.openTransaction("outer")
        sw.extrude_faces(self.surf, [0], 0.5)
        sw.loop_cut(self.surf, (4, 5))
        self.doc.commitTransaction()
        self.assertEqual(len(self.doc.UndoNames), steps + 1)
        self.assertEqual(self.doc.UndoNames[0], "outer")

    def test_unused_stored_points_keep_the_stored_numbering(self):
        pts = np.vstack([[[5.0, 5.0, 5.0]], POINTS])           # point 0 is used by no face
        faces = [tuple(v + 1 for v in f) for f in FACES]
        surf = sw.make_subdiv_surface(points=pts, faces=faces, levels=1, doc=self.doc,
                                      name="Loose")
        sw.set_sharpness(surf, [(1, 2)], 1.0)                 # (0,0,0)-(0,0,1)
        edit = sw.loop_cut(surf, (1, 2))
        self.assertEqual(edit.point_map[0], -1)
        self.assertEqual(len(surf.CagePoints), 12)             # stored compact
        self.assertEqual(sharp_by_points(surf), {
            frozenset({(0.0, 0.0, 0.0), (0.0, 0.0, 0.5)}): 1.0,
            frozenset({(0.0, 0.0, 0.5), (0.0, 0.0, 1.0)}): 1.0})


class TestMove(EditCase):
    def test_move_by_delta_and_to_positions(self):
        before = snapshot(self.surf)
        builds = self.surf.Proxy.plan_builds
        sw.move_cage_points(self.surf, [6, 7], delta=FreeCAD.Vector(0, 0, 2))
        pts, _ = stored(self.surf)
        np.testing.assert_allclose(pts[[6, 7]], [[1, 1, 2], [1, 1, 3]])
        np.testing.assert_allclose(pts[:6], POINTS[:6])
        self.assertEqual(self.surf.Proxy.plan_builds, builds)   # same topology: stencils reused
        self.check_mesh()
        self.check_undo(before, snapshot(self.surf))
        sw.move_cage_points(self.surf, [0], positions=[(-1, -1, -1)])
        np.testing.assert_allclose(stored(self.surf)[0][0], [-1, -1, -1])

    def test_transform(self):
        face = list(FACES[1])                          # x = 1, centroid (1, .5, .5)
        sw.transform_cage_points(self.surf, face, rotation=((1, 0, 0), 90))
        pts, _ = stored(self.surf)
        np.testing.assert_allclose(pts[4], [1, 1, 0], atol=1e-12)   # (1,0,0) turns to (1,1,0)
        sw.transform_cage_points(self.surf, face, rotation=FreeCAD.Rotation(
            FreeCAD.Vector(1, 0, 0), -90))
        np.testing.assert_allclose(stored(self.surf)[0], POINTS, atol=1e-12)
        sw.transform_cage_points(self.surf, face, scale=0.5, center=(1, 0, 0))
        np.testing.assert_allclose(stored(self.surf)[0][7], [1, 0.5, 0.5])
        self.check_mesh()


class TestSource(DocCase):
    def test_edit_refused_then_detach_keeps_the_surface(self):
        self.doc.UndoMode = 1
        box = self.doc.addObject("Part::Box", "Box")
        surf = sw.make_subdiv_surface(source=box, levels=2, doc=self.doc)
        sw.set_sharpness(surf, [tuple(sw.cage_edges(surf)[0])], float("inf"))
        self.assertTrue(surf.isValid(), surf.Status)
        with self.assertRaises(CageError) as ctx:
            sw.extrude_faces(surf, [0], 1.0)
        self.assertIn("detach_source", str(ctx.exception))
        mesh = mesh_points(surf.Mesh)
        sharp = dict(surf.Sharpness)
        sw.detach_source(surf)
        self.assertIsNone(surf.Source)
        self.assertTrue(surf.isValid(), surf.Status)
        np.testing.assert_array_equal(mesh_points(surf.Mesh), mesh)
        self.assertEqual(dict(surf.Sharpness), sharp)
        box.Length = 20                                # no longer followed
        self.doc.recompute()
        np.testing.assert_array_equal(mesh_points(surf.Mesh), mesh)
        sw.extrude_faces(surf, [0], 1.0)               # editable now
        self.assertEqual(len(surf.CageFaceSizes), 10)
        self.doc.undo()
        self.doc.undo()
        self.doc.recompute()
        self.assertEqual(surf.Source, box)
        with self.assertRaises(CageError):
            sw.detach_source(sw.make_cage_primitive("cube", doc=self.doc))


OBJ = """v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
t crease 2/1/0 0 1 3.5
t corner 1/1/0 6 2.0
t hole 1/0/0 1
t interpolateboundary 1/0/0 1
"""


class TestFiles(DocCase):
    def setUp(self):
        super().setUp()
        self.tmp = tempfile.mkdtemp(prefix="subdiv-cage-files-")

    def path(self, name):
        return os.path.join(self.tmp, name)

    def test_import_obj_keeps_tags_and_export_writes_them_back(self):
        with open(self.path("tagged.obj"), "w") as f:
            f.write(OBJ)
        surf = sw.import_cage(self.path("tagged.obj"), doc=self.doc, levels=1)
        self.assertTrue(surf.isValid(), surf.Status)
        self.assertEqual(surf.Label, "tagged")
        self.assertEqual(cage_counts(surf), (8, 12, 6))
        self.assertEqual(list(surf.CageFaceSizes), [4] * 6)         # polygons, not triangles
        self.assertEqual(dict(surf.Sharpness), {"0-1": "3.5"})
        self.assertEqual(dict(surf.CornerSharpness), {"6": "2.0"})
        self.assertEqual(list(surf.HoleFaces), [1])
        self.assertEqual(surf.BoundaryMode, "edge-and-corner")
        sw.export_cage(surf, self.path("back.obj"))
        back = cage_io.read(self.path("back.obj"))
        np.testing.assert_array_equal(back.points, stored(surf)[0])
        self.assertEqual(back.faces, stored(surf)[1])
        self.assertEqual({frozenset(k): v for k, v in back.sharpness.items()},
                         {frozenset((0, 1)): 3.5})
        self.assertEqual(back.corner_sharpness, {6: 2.0})
        self.assertEqual(np.flatnonzero(back.face_holes).tolist(), [1])
        self.assertEqual(back.boundary, "edge-and-corner")

    def test_off_and_ply_round_trip(self):
        surf = sw.make_subdiv_surface(points=POINTS, faces=FACES, levels=1, doc=self.doc)
        sw.extrude_faces(surf, [0], 0.5)
        for ext in ("off", "ply"):
            sw.export_cage(surf, self.path(f"c.{ext}"))
            again = sw.import_cage(self.path(f"c.{ext}"), doc=self.doc, levels=1)
            self.assertTrue(again.isValid(), again.Status)
            np.testing.assert_array_equal(stored(again)[0], stored(surf)[0])
            self.assertEqual(stored(again)[1], stored(surf)[1])
            np.testing.assert_array_equal(mesh_points(again.Mesh), mesh_points(surf.Mesh))

    def test_bad_file_makes_nothing(self):
        with open(self.path("bad.obj"), "w") as f:
            f.write("v 0 0 0\nv 1 0 0\nf 1 2\n")
        count = len(self.doc.Objects)
        with self.assertRaises(CageError) as ctx:
            sw.import_cage(self.path("bad.obj"), doc=self.doc)
        self.assertIn("bad.obj", str(ctx.exception))
        self.assertEqual(len(self.doc.Objects), count)
