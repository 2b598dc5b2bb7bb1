"""Cage numbering from Part sources is the same on every FreeCAD version (the shape's own vertex
order), and per-edge / per-vertex / per-face values stay on the same geometric elements when the
numbering changes: a source edit that renumbers, a document saved before the change (issue 12)."""

import os
import tempfile

import numpy as np

import FreeCAD
import Part
from subdiv_app_helpers import DocCase

import SubdivWorkbench as sw
from SubdivWorkbench.app import convert, surface

L, W, H = 4.0, 3.0, 2.0


def cage_points(surf):
    return np.array([tuple(p) for p in surf.CagePoints], dtype=float).reshape(-1, 3)


def at(points, xyz):
    """The number of the point at ``xyz`` (exactly one)."""
    hit = np.flatnonzero(np.linalg.norm(points - np.asarray(xyz, dtype=float), axis=1) < 1e-9)
    assert len(hit) == 1, (xyz, hit)
    return int(hit[0])


def keyed_positions(surf, name):
    """``{(position of i, position of j): value}`` of an edge map: what the user sees."""
    pts = cage_points(surf)
    out = {}
    for k, v in dict(getattr(surf, name)).items():
        i, j = (int(s) for s in k.split("-"))
        out[(tuple(pts[i].round(9)), tuple(pts[j].round(9)))] = v
    return out


def old_numbering(shape):
    """The cage as the workbench numbered Part sources before issue 12: corners in the order of
    each face's ``OuterWire.OrderedVertexes`` (reversed where the wire runs against the face),
    welded by first occurrence. Written out here, independently of :mod:`convert`."""
    corners, faces = [], []
    for face in shape.Faces:
        poly = [tuple(v.Point) for v in face.OuterWire.OrderedVertexes]
        p = np.array(poly)
        normal = 0.5 * np.cross(p, np.roll(p, -1, axis=0)).sum(axis=0)
        u0, u1, v0, v1 = face.ParameterRange
        if np.dot(normal, tuple(face.normalAt(0.5 * (u0 + u1), 0.5 * (v0 + v1)))) < 0:
            poly = poly[::-1]
        ids = []
        for q in poly:
            for k, c in enumerate(corners):
                if np.linalg.norm(np.subtract(c, q)) < 1e-9:
                    ids.append(k)
                    break
            else:
                corners.append(q)
                ids.append(len(corners) - 1)
        faces.append(ids)
    return np.array(corners, dtype=float), faces


def box_edges(shape):
    """The shape's edges as pairs of end points (rounded), undirected."""
    return {frozenset((tuple(np.round(tuple(e.Vertexes[0].Point), 9)),
                       tuple(np.round(tuple(e.Vertexes[-1].Point), 9)))) for e in shape.Edges}


class TestStableNumbering(DocCase):
    def make_box(self):
        box = self.doc.addObject("Part::Box", "Box")
        box.Length, box.Width, box.Height = L, W, H
        self.doc.recompute()
        return box

    def test_part_box_is_numbered_by_its_own_vertexes(self):
        box = self.make_box()
        points, faces = convert.cage_data_from_shape(box.Shape)
        ref = np.array([tuple(v.Point) for v in box.Shape.Vertexes], dtype=float)
        np.testing.assert_array_equal(points, ref)
        # OCCT's box vertex order (BRepPrimAPI_MakeBox), the same on 0.20.2 (OCCT 7.6) and 1.0
        # (OCCT 7.8): x slowest, then y, then z from the top
        expect = [(x, y, z) for x in (0, L) for y in (0, W) for z in (H, 0)]
        self.assertEqual([tuple(p) for p in points.tolist()], expect)
        self.assertEqual(len(faces), 6)
        self.assertTrue(all(f[0] == min(f) for f in faces), faces)
        # every cage edge is a box edge (the polygons follow the faces)
        edges = {frozenset((tuple(points[a]), tuple(points[b])))
                 for f in faces for a, b in zip(f, f[1:] + f[:1])}
        self.assertEqual(edges, box_edges(box.Shape))

    def test_welded_and_loose_vertices(self):
        """Two boxes sharing a face: the shared corners welded to the first vertex with that
        position; a loose vertex on no face is not a cage point."""
        a = Part.makeBox(1, 1, 1)
        b = Part.makeBox(1, 1, 1, FreeCAD.Vector(1, 0, 0))
        loose = Part.Vertex(FreeCAD.Vector(5, 5, 5))
        shape = Part.makeCompound([loose, Part.makeShell(a.Faces + b.Faces)])
        points, faces = convert.cage_data_from_shape(shape)
        verts = [tuple(v.Point) for v in shape.Vertexes]
        order = []
        for p in verts:
            if p != (5, 5, 5) and p not in order:
                order.append(p)
        self.assertEqual([tuple(p) for p in points.tolist()], order)
        self.assertEqual(len(points), 12)
        self.assertEqual(max(max(f) for f in faces), 11)

    def test_edit_that_keeps_the_topology_keeps_the_keys(self):
        """Length doubled and the box turned 90 degrees about z: every point of the edge moves,
        the faces stay the same point numbers, so the key stays on its (moved) edge."""
        box = self.make_box()
        surf = sw.make_subdiv_surface(source=box, levels=1, doc=self.doc)
        pts = cage_points(surf)
        i, j = at(pts, (L, 0, 0)), at(pts, (L, 0, H))
        sw.set_sharpness(surf, [(i, j)], float("inf"))
        before = dict(surf.Sharpness)
        box.Length = 2 * L
        box.Placement.Rotation = FreeCAD.Rotation(FreeCAD.Vector(0, 0, 1), 90)
        self.doc.recompute()
        self.assertTrue(surf.isValid(), surf.Status)
        self.assertEqual(dict(surf.Sharpness), before)
        self.assertNotIn("renumbered", surf.Status)
        pts = cage_points(surf)                # (x, y, z) -> (-y, x, z); x = L became 2 L
        np.testing.assert_allclose(pts[[i, j]], [(0, 2 * L, 0), (0, 2 * L, H)], atol=1e-9)

    def test_renumbered_source_values_follow_by_position(self):
        box = self.make_box()
        surf = sw.make_subdiv_surface(source=box, levels=1, doc=self.doc)
        pts = cage_points(surf)
        e1 = (at(pts, (0, 0, 0)), at(pts, (L, 0, 0)))
        e2 = (at(pts, (L, W, 0)), at(pts, (L, W, H)))
        sw.set_sharpness(surf, [e1], float("inf"))
        sw.set_sharpness(surf, [e2], 2.5)
        sw.set_knot_spacing(surf, [e2], 0.5, directed=True)
        sw.set_corner_sharpness(surf, [at(pts, (0, W, H))], 3.0)
        top = next(k for k, f in enumerate(surface.stored_cage(surf)[1][0][:-1])
                   if np.allclose(pts[surf.CageFaceIndices[f:f + 4]][:, 2], H))
        sw.set_holes(surf, [top])
        want = keyed_positions(surf, "Sharpness")
        want_k = keyed_positions(surf, "KnotSpacings")
        # the same solid built face by face in another order: other vertex numbers
        cpts, cfaces = old_numbering(box.Shape)
        faces = [Part.Face(Part.makePolygon([FreeCAD.Vector(*cpts[v]) for v in f[1:] + f[:2]]))
                 for f in reversed(cfaces)]
        other = self.doc.addObject("Part::Feature", "Other")
        other.Shape = Part.Solid(Part.Shell(faces))
        self.assertNotEqual([tuple(v.Point) for v in other.Shape.Vertexes],
                            [tuple(v.Point) for v in box.Shape.Vertexes])
        surf.Source = other
        self.doc.recompute()
        self.assertTrue(surf.isValid(), surf.Status)
        self.assertIn("renumbered", surf.Status)
        self.assertEqual(keyed_positions(surf, "Sharpness"), want)
        self.assertEqual(keyed_positions(surf, "KnotSpacings"), want_k)
        pts = cage_points(surf)
        self.assertEqual(dict(surf.CornerSharpness), {str(at(pts, (0, W, H))): "3.0"})
        hole = [int(v) for v in surface.stored_cage(surf)[1][1]]
        sizes = [int(s) for s in surf.CageFaceSizes]
        start = int(np.sum(sizes[:surf.HoleFaces[0]]))
        np.testing.assert_allclose(pts[hole[start:start + 4]][:, 2], H)

    def test_value_whose_edge_is_gone_is_reported_not_moved(self):
        """The source's front face split in two: the bottom front edge becomes two edges, so
        its crease has nowhere to go; the other crease follows its edge."""
        box = self.make_box()
        surf = sw.make_subdiv_surface(source=box, levels=1, doc=self.doc)
        pts = cage_points(surf)
        gone = (at(pts, (0, 0, 0)), at(pts, (L, 0, 0)))
        kept = (at(pts, (0, W, 0)), at(pts, (0, W, H)))
        sw.set_sharpness(surf, [gone, kept], float("inf"))
        want = {k: v for k, v in keyed_positions(surf, "Sharpness").items()
                if (0, W, 0) in k}
        m0, m1 = FreeCAD.Vector(L / 2, 0, 0), FreeCAD.Vector(L / 2, 0, H)
        p = [FreeCAD.Vector(*c) for c in
             [(0, 0, 0), (L, 0, 0), (L, W, 0), (0, W, 0), (0, 0, H), (L, 0, H), (L, W, H),
              (0, W, H)]]
        polys = [[p[0], p[3], p[2], p[1], m0], [p[4], m1, p[5], p[6], p[7]],
                 [p[0], m0, m1, p[4]], [m0, p[1], p[5], m1], [p[1], p[2], p[6], p[5]],
                 [p[2], p[3], p[7], p[6]], [p[3], p[0], p[4], p[7]]]
        split = self.doc.addObject("Part::Feature", "Split")
        split.Shape = Part.Solid(Part.Shell([Part.Face(Part.makePolygon(q + q[:1]))
                                             for q in polys]))
        self.assertTrue(split.Shape.isValid())
        surf.Source = split
        self.doc.recompute()
        self.assertTrue(surf.isValid(), surf.Status)
        self.assertEqual(keyed_positions(surf, "Sharpness"), want)
        self.assertIn("1 Sharpness values whose cage element is no longer found", surf.Status)
        self.assertIn(f"{gone[0]}-{gone[1]}", surf.Status)


class TestDocumentsSavedBeforeTheChange(DocCase):
    """A document made the old way: the stored cage and the keys numbered as before issue 12
    (by OrderedVertexes, or by any other numbering), no CageNumbering property."""

    def old_document(self, permute=None):
        box = self.doc.addObject("Part::Box", "Box")
        box.Length, box.Width, box.Height = L, W, H
        self.doc.recompute()
        points, faces = old_numbering(box.Shape)
        if permute is not None:                      # any numbering at all
            order = np.random.default_rng(permute).permutation(len(points))
            inv = np.argsort(order)
            points = points[order]
            faces = [[int(inv[v]) for v in f] for f in faces]
        surf = sw.make_subdiv_surface(points=points, faces=faces, levels=1, doc=self.doc)
        a, b = at(points, (0, 0, 0)), at(points, (L, 0, 0))
        c, d = at(points, (L, W, 0)), at(points, (L, W, H))
        surf.Sharpness = {f"{min(a, b)}-{max(a, b)}": "inf", f"{min(c, d)}-{max(c, d)}": "2.5"}
        surf.KnotSpacings = {f"{c}-{d}": "0.5"}
        surf.CornerSharpness = {str(at(points, (0, W, H))): "3.0"}
        surf.Source = box
        surf.removeProperty("CageNumbering")
        # the stored cage is the old one (as a recompute before the change left it)
        convert.store_cage(surf, points, faces)
        want = {"Sharpness": keyed_positions(surf, "Sharpness"),
                "KnotSpacings": keyed_positions(surf, "KnotSpacings")}
        name = surf.Name
        path = os.path.join(tempfile.mkdtemp(prefix="subdiv-old-"), "old.FCStd")
        self.doc.saveAs(path)
        FreeCAD.closeDocument(self.doc.Name)
        self.doc = FreeCAD.openDocument(path)
        return self.doc.getObject(name), want

    def check_reopened(self, surf, want):
        self.assertIn("CageNumbering", surf.PropertiesList)
        self.assertEqual(surf.CageNumbering, surface.CAGE_NUMBERING)
        box = self.doc.getObject("Box")
        np.testing.assert_array_equal(
            cage_points(surf), np.array([tuple(v.Point) for v in box.Shape.Vertexes]))
        for name, value in want.items():
            self.assertEqual(keyed_positions(surf, name), value, name)
        pts = cage_points(surf)
        self.assertEqual(dict(surf.CornerSharpness), {str(at(pts, (0, W, H))): "3.0"})
        # and they are still there after an edit and a recompute
        box.Height = 2 * H
        self.doc.recompute()
        self.assertTrue(surf.isValid(), surf.Status)
        pts = cage_points(surf)
        sharp = {frozenset(map(int, k.split("-"))): v for k, v in dict(surf.Sharpness).items()}
        self.assertEqual(sharp, {frozenset((at(pts, (0, 0, 0)), at(pts, (L, 0, 0)))): "inf",
                                 frozenset((at(pts, (L, W, 0)), at(pts, (L, W, 2 * H)))): "2.5"})

    def test_ordered_vertexes_numbering_is_renumbered_on_opening(self):
        self.check_reopened(*self.old_document())

    def test_any_old_numbering_is_renumbered_on_opening(self):
        for seed in (1, 2):
            with self.subTest(seed=seed):
                self.check_reopened(*self.old_document(permute=seed))
                FreeCAD.closeDocument(self.doc.Name)
                self.doc = FreeCAD.newDocument(f"SubdivOld{seed}")


class TestRemap(DocCase):
    def test_directed_keys_keep_their_direction_and_unmatched_are_lost(self):
        from SubdivWorkbench.app import edgedata
        old = np.array([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)], dtype=float)
        perm = [2, 0, 3, 1]                          # new number of old point k
        new = np.empty_like(old)
        new[perm] = old
        new[perm[3]] = (0, 1.5, 0)                   # old point 3 moved: nothing is there now
        old_faces = [(0, 1, 2, 3)]
        new_faces = [tuple(perm[v] for v in f) for f in old_faces]
        values = {"KnotSpacings": ("edge", {"0-1": "0.5", "1-0": "2.0", "2-3": "1.5"}),
                  "CornerSharpness": ("vertex", {"1": "inf", "3": "1.0"}),
                  "HoleFaces": ("face", [0])}
        moved, lost = edgedata.remap(old, old_faces, new, new_faces, values, 1e-9)
        self.assertEqual(moved["KnotSpacings"], {"2-0": "0.5", "0-2": "2.0"})
        self.assertEqual(lost["KnotSpacings"], ["2-3"])
        self.assertEqual(moved["CornerSharpness"], {"0": "inf"})
        self.assertEqual(lost["CornerSharpness"], ["3"])
        self.assertEqual((moved["HoleFaces"], lost["HoleFaces"]), ([], ["0"]))
