"""FreeCAD features under hostile input (issue 13): refusals before anything is added or
stored, Source loops, tampered documents, atomic exports with clear messages."""

import os
import re
import tempfile
import zipfile

import numpy as np
from hypothesis import given, settings, strategies as st

import FreeCAD
import Part
from subdiv_app_helpers import DocCase, mesh_points

import SubdivWorkbench as sw
from SubdivWorkbench.core import CageError, available_schemes
from SubdivWorkbench.core.cage import Cage

CUBE_POINTS = [[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)]
CUBE_FACES = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]

FUZZ = settings(max_examples=25, deadline=3000)


def rewrite(path, out, member, change):
    """A copy of the FCStd ``path`` with ``change(bytes) -> bytes`` applied to ``member``."""
    with zipfile.ZipFile(path) as zin, zipfile.ZipFile(out, "w") as zout:
        for info in zin.infolist():
            data = zin.read(info.filename)
            if info.filename == member:
                data = change(data)
            zout.writestr(info, data)
    return out


class TestMakeValidatesFirst(DocCase):
    @FUZZ
    @given(st.one_of(
        st.fixed_dictionaries({"scheme": st.text(max_size=8)}),
        st.fixed_dictionaries({"levels": st.one_of(
            st.none(), st.text(max_size=3), st.just(float("nan")), st.just(float("inf")),
            st.floats(0.1, 3).filter(lambda v: v != int(v)), st.integers(13, 10 ** 12),
            st.integers(max_value=-1))}),
        st.fixed_dictionaries({"boundary": st.text(max_size=6)}),
        st.fixed_dictionaries({"faces": st.just(np.array(CUBE_FACES, float) + 0.5)}),
        st.fixed_dictionaries({"points": st.just(np.array(CUBE_POINTS) + 1j)})))
    def test_bad_arguments_raise_and_add_nothing(self, bad):
        if bad.get("scheme", "").strip().lower().replace("_", "-").replace(" ", "-") in \
                available_schemes() or bad.get("boundary") in ("edge-only", "none",
                                                                  "edge-and-corner"):
            return
        args = dict(points=CUBE_POINTS, faces=CUBE_FACES, doc=self.doc)
        args.update(bad)
        before = [o.Name for o in self.doc.Objects]
        with self.assertRaises(CageError):
            sw.make_subdiv_surface(**args)
        self.assertEqual([o.Name for o in self.doc.Objects], before)

    def test_bad_shape_arguments_add_nothing(self):
        for bad in (dict(depth=10 ** 8), dict(depth="abc"), dict(depth=0), dict(scheme="loop"),
                    dict(faces=[(0, 1, 2, 99)])):
            args = dict(points=CUBE_POINTS, faces=CUBE_FACES, doc=self.doc)
            args.update(bad)
            with self.assertRaises(CageError, msg=bad):
                sw.make_subdiv_shape(**args)
            self.assertEqual(self.doc.Objects, [])

    def test_bad_primitive_parameters_are_refused_at_once(self):
        import time
        for kind, params in (("cube", dict(divisions=10 ** 7)), ("cube", dict(divisions="abc")),
                             ("cube", dict(size=float("nan"))), ("torus", dict(sides=2.5)),
                             ("plane", dict(nx=True)), ("cylinder", dict(caps="no")),
                             ("cube", dict(colour=1)), ("sphere", {}),
                             ("torus", dict(major_radius=1, minor_radius=2))):
            t0 = time.perf_counter()
            with self.assertRaises(CageError, msg=(kind, params)):
                sw.make_cage_primitive(kind, doc=self.doc, **params)
            self.assertLess(time.perf_counter() - t0, 1.0)
        self.assertEqual(self.doc.Objects, [])

    def test_edits_that_name_no_edge_or_vertex_are_refused(self):
        surf = sw.make_subdiv_surface(points=CUBE_POINTS, faces=CUBE_FACES, levels=1,
                                      doc=self.doc)
        for call in (lambda: sw.set_sharpness(surf, [(0, 7)], 2.0),
                     lambda: sw.set_sharpness(surf, [(0.5, 1)], 2.0),
                     lambda: sw.set_sharpness(surf, ["0-1-2"], 2.0),
                     lambda: sw.set_knot_spacing(surf, [(0, 99)], 1.0),
                     lambda: sw.set_corner_sharpness(surf, [8], 1.0),
                     lambda: sw.set_holes(surf, [6]),
                     lambda: sw.set_holes(surf, np.array([0.5])),
                     lambda: sw.set_cage(surf, CUBE_POINTS, ["0132"] * 6),
                     lambda: sw.set_cage_points(surf, np.array(CUBE_POINTS) + 1j)):
            with self.assertRaises(CageError):
                call()
        self.assertEqual(dict(surf.Sharpness), {})
        self.assertEqual(len(surf.CagePoints), 8)

    def test_duplicate_edge_keys_with_different_values_are_an_error(self):
        surf = sw.make_subdiv_surface(points=CUBE_POINTS, faces=CUBE_FACES, levels=1,
                                      doc=self.doc)
        good = mesh_points(surf.Mesh)
        surf.Sharpness = {"0-1": "2.0", "1-0": "3.0"}
        self.doc.recompute()
        self.assertFalse(surf.isValid())
        self.assertIn("twice", surf.Status)
        np.testing.assert_array_equal(mesh_points(surf.Mesh), good)


class TestSourceLoops(DocCase):
    def test_a_surface_cannot_be_its_own_source(self):
        surf = sw.make_subdiv_surface(points=CUBE_POINTS, faces=CUBE_FACES, levels=2,
                                      doc=self.doc)
        cage = [tuple(p) for p in surf.CagePoints]
        for _ in range(3):
            surf.Source = surf
            self.doc.recompute()
            self.assertFalse(surf.isValid())
            self.assertIn("loop", surf.Status)
            self.assertEqual([tuple(p) for p in surf.CagePoints], cage)   # the cage is kept
        surf.Source = None
        self.doc.recompute()
        self.assertTrue(surf.isValid(), surf.Status)
        self.assertEqual(len(surf.CagePoints), 8)

    def test_a_cycle_through_another_surface_is_refused(self):
        a = sw.make_subdiv_surface(points=CUBE_POINTS, faces=CUBE_FACES, levels=1,
                                   doc=self.doc, name="A")
        b = sw.make_subdiv_surface(source=a, levels=1, doc=self.doc, name="B")
        cage = [tuple(p) for p in a.CagePoints]
        a.Source = b
        self.doc.recompute()
        self.assertIn("loop", a.Status + b.Status)
        self.assertEqual([tuple(p) for p in a.CagePoints], cage)


class TestTamperedDocuments(DocCase):
    def setUp(self):
        super().setUp()
        self.tmp = tempfile.mkdtemp(prefix="subdiv-hostile-")

    def save_and_tamper(self, obj, member_of, change):
        name = obj.Name
        path = os.path.join(self.tmp, "orig.FCStd")
        self.doc.saveAs(path)
        with zipfile.ZipFile(path) as z:
            xml = z.read("Document.xml").decode()
        member = member_of(xml, name)
        FreeCAD.closeDocument(self.doc.Name)
        out = rewrite(path, os.path.join(self.tmp, "bad.FCStd"), member, change)
        self.doc = FreeCAD.openDocument(out)
        return self.doc.getObject(name)

    def test_truncated_cage_points_are_found(self):
        surf = sw.make_subdiv_surface(points=CUBE_POINTS, faces=CUBE_FACES, levels=1,
                                      doc=self.doc)

        def member(xml, name):
            block = xml[xml.index(f'<Object name="{name}"'):]
            return re.search(r'name="CagePoints".*?<VectorList file="([^"]+)"', block,
                             re.S).group(1)
        obj = self.save_and_tamper(surf, member, lambda data: data[:len(data) // 2])
        self.assertIn("truncated", obj.Status)
        obj.touch()
        self.doc.recompute()
        self.assertFalse(obj.isValid())
        self.assertIn("truncated", obj.Status)
        sw.set_cage(obj, CUBE_POINTS, CUBE_FACES)        # a new cage clears the doubt
        self.assertTrue(obj.isValid(), obj.Status)

    def test_a_tampered_depth_is_range_checked(self):
        shp = sw.make_subdiv_shape(points=CUBE_POINTS, faces=CUBE_FACES, doc=self.doc)
        self.assertTrue(shp.isValid(), shp.Status)

        def change(data):
            text = data.decode()
            at = text.index('name="Depth"')
            head, tail = text[:at], text[at:]
            tail = re.sub(r'<Integer value="\d+"', '<Integer value="100000000"', tail, count=1)
            return (head + tail).encode()
        obj = self.save_and_tamper(shp, lambda xml, name: "Document.xml", change)
        self.assertIn("Depth 100000000", obj.Status)
        self.assertEqual(obj.Depth, 3)
        obj.touch()
        self.doc.recompute()                              # quick, not a hang
        self.assertTrue(obj.isValid(), obj.Status)

    def test_a_proxy_restored_onto_the_wrong_object_type_is_refused(self):
        from SubdivWorkbench.app.surface import SubdivSurface
        fake = self.doc.addObject("Part::FeaturePython", "Fake")
        SubdivSurface(fake)                               # what a tampered file restores
        fake.Status = "catmull-clark, 2 levels: fine"
        obj = self.save_and_tamper(fake, lambda xml, name: "Document.xml", lambda d: d)
        self.assertIn("Part::FeaturePython", obj.Status)
        self.assertTrue(obj.Status.startswith("Error"))
        obj.touch()
        self.doc.recompute()
        self.assertFalse(obj.isValid())
        self.assertIn("Part::FeaturePython", obj.Status)


class TestExports(DocCase):
    def setUp(self):
        super().setUp()
        self.tmp = tempfile.mkdtemp(prefix="subdiv-export-")
        self.surf = sw.make_subdiv_surface(points=CUBE_POINTS, faces=CUBE_FACES, levels=1,
                                           doc=self.doc)

    def test_a_missing_folder_is_named(self):
        shp = sw.make_subdiv_shape(surface=self.surf, doc=self.doc)
        for call, ext in ((sw.export_mesh, "stl"), (sw.export_shape, "step"),
                          (sw.export_shape, "iges"), (sw.export_shape, "brep")):
            target = os.path.join(self.tmp, "missing", f"out.{ext}")
            with self.assertRaises(CageError) as ctx:
                call(self.surf if call is sw.export_mesh else shp, target)
            self.assertIn("does not exist", str(ctx.exception))

    def test_exports_replace_the_file_whole_and_keep_its_mode(self):
        shp = sw.make_subdiv_shape(surface=self.surf, doc=self.doc)
        for call, obj, ext in ((sw.export_mesh, self.surf, "stl"), (sw.export_mesh, self.surf,
                                                                     "obj"),
                               (sw.export_shape, shp, "step"), (sw.export_shape, shp, "brep")):
            target = os.path.join(self.tmp, f"out.{ext}")
            with open(target, "w") as f:
                f.write("previous")
            os.chmod(target, 0o600)
            call(obj, target)
            self.assertEqual(os.stat(target).st_mode & 0o777, 0o600)
            self.assertGreater(os.path.getsize(target), 100)
        self.assertEqual(sorted(os.listdir(self.tmp)),
                         ["out.brep", "out.obj", "out.step", "out.stl"])
        back = Part.read(os.path.join(self.tmp, "out.brep"))
        self.assertAlmostEqual(back.Volume, shp.Shape.Volume, places=6)

    def test_a_failed_export_keeps_the_previous_file(self):
        target = os.path.join(self.tmp, "keep.step")
        with open(target, "w") as f:
            f.write("previous")
        with self.assertRaises(CageError):
            sw.export_shape(Part.Shape(), target)           # nothing to export
        with open(target) as f:
            self.assertEqual(f.read(), "previous")
        self.assertEqual(os.listdir(self.tmp), ["keep.step"])


class TestDegenerateShapes(DocCase):
    def test_tiny_and_flat_cages_give_a_clear_message(self):
        tiny = (np.array(CUBE_POINTS, float) * 1e-9).tolist()
        line = [[t, 0, 0] for t in range(8)]
        for pts, words in ((tiny, "too small"), (line, "degenerate")):
            shp = sw.make_subdiv_shape(points=pts, faces=CUBE_FACES, doc=self.doc)
            self.assertFalse(shp.isValid())
            self.assertIn(words, shp.Status)
            self.assertNotIn("{", shp.Status)                 # no raw dict


def test_cage_digest_round_trip_is_stable():
    """A saved and reopened cage matches its digest (no false alarms)."""
    doc = FreeCAD.newDocument("DigestRoundTrip")
    try:
        rng = np.random.default_rng(3)
        pts = (np.array(CUBE_POINTS, float) + rng.normal(0, 0.01, (8, 3))).tolist()
        name = sw.make_subdiv_surface(points=pts, faces=CUBE_FACES, levels=1, doc=doc).Name
        path = os.path.join(tempfile.mkdtemp(prefix="subdiv-digest-"), "d.FCStd")
        doc.saveAs(path)
        FreeCAD.closeDocument(doc.Name)
        doc = FreeCAD.openDocument(path)
        obj = doc.getObject(name)
        assert not obj.Status.startswith("Error"), obj.Status
        obj.touch()
        doc.recompute()
        assert obj.isValid(), obj.Status
        Cage(np.array([tuple(p) for p in obj.CagePoints]), CUBE_FACES)
    finally:
        FreeCAD.closeDocument(doc.Name)


class TestTamperedProperties(DocCase):
    """Property values a tampered file (or a careless macro) can hold: the recompute either
    succeeds or fails with a CageError message in Status (never a raw Python error), and a
    failure keeps the previous Mesh."""

    text = st.text(alphabet="0123456789-.,einfa x", max_size=8)

    @settings(max_examples=40, deadline=5000)
    @given(st.dictionaries(text, text, max_size=3), st.dictionaries(text, text, max_size=3),
           st.dictionaries(text, text, max_size=3),
           st.lists(st.integers(-5, 10 ** 12), max_size=3),
           st.floats(allow_nan=True), st.floats(allow_nan=True))
    def test_any_property_values_give_a_result_or_a_clear_error(self, sharp, knots, corners,
                                                                 holes, default_knot, weld):
        if not hasattr(self, "surf"):
            self.surf = sw.make_subdiv_surface(points=CUBE_POINTS, faces=CUBE_FACES, levels=1,
                                               doc=self.doc)
        self.surf.Sharpness, self.surf.KnotSpacings = {}, {}
        self.surf.CornerSharpness, self.surf.HoleFaces = {}, []
        self.surf.DefaultKnotSpacing = 1.0
        self.doc.recompute()
        good = mesh_points(self.surf.Mesh)
        self.surf.Sharpness, self.surf.KnotSpacings = sharp, knots
        self.surf.CornerSharpness, self.surf.HoleFaces = corners, holes
        self.surf.DefaultKnotSpacing = default_knot
        self.surf.WeldTolerance = weld
        self.surf.Scheme = "nurss-quadratic" if knots else "catmull-clark"
        self.doc.recompute()
        if self.surf.isValid():
            self.assertTrue(np.isfinite(mesh_points(self.surf.Mesh)).all())
            return
        self.assertTrue(self.surf.Status.startswith("Error: "), self.surf.Status)
        self.assertIsNone(re.match(r"Error: [A-Za-z]*(Error|Exception): ", self.surf.Status),
                          self.surf.Status)
        np.testing.assert_array_equal(mesh_points(self.surf.Mesh), good)
