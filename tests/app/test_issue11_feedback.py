"""Issue 11, headless: curved faces named, ignored values noted by scheme, progress callables with
cancel that keeps the previous result, preferences read by the features, the B-rep depth and
output-limit preferences, analysis progress (no GUI)."""

import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import FreeCAD  # noqa: E402

from subdiv_app_helpers import DocCase, catmull_clark_counts  # noqa: E402

import SubdivWorkbench as sw  # noqa: E402
from SubdivWorkbench.app import preferences as prefs, primitives, progress  # noqa: E402
from SubdivWorkbench.core import Cancelled  # noqa: E402


class CancelAt:
    """A stand-in reporter that says "cancel" at update number ``at``."""

    def __init__(self, at):
        self.at, self.calls, self.closed = at, 0, 0

    def factory(self, text, total):
        self.text = text
        return self

    def update(self, done, total):
        self.calls += 1
        return self.calls < self.at

    def close(self):
        self.closed += 1


class TestCurvedSources(DocCase):
    def test_sphere_says_curved_faces_cannot_be_a_cage(self):
        sphere = self.doc.addObject("Part::Sphere", "Sphere")
        self.doc.recompute()
        surf = sw.make_subdiv_surface(source=sphere, doc=self.doc)
        self.assertFalse(surf.isValid())
        self.assertIn("curved faces cannot be a cage", surf.Status)
        self.assertIn("Face1", surf.Status)
        self.assertNotIn("TypeError", surf.Status)

    def test_cylinder_names_its_curved_side(self):
        cyl = self.doc.addObject("Part::Cylinder", "Cylinder")
        self.doc.recompute()
        surf = sw.make_subdiv_surface(source=cyl, doc=self.doc)
        self.assertFalse(surf.isValid())
        self.assertIn("curved faces cannot be a cage (a cage needs planar polygon faces): Face1",
                      surf.Status)
        # the flat caps have circular edges: curved edges, not curved faces
        self.assertIn("faces with curved edges: Face2, Face3", surf.Status)


class TestIgnoredValues(DocCase):
    def cube(self, scheme):
        pts, faces = primitives.cube(10.0)
        return sw.make_subdiv_surface(points=pts, faces=faces, scheme=scheme, levels=1,
                                      doc=self.doc)

    def test_knots_under_catmull_clark_and_sharpness_under_nurss(self):
        surf = self.cube("catmull-clark")
        plain = surf.Mesh.CountPoints
        sw.set_knot_spacing(surf, [(0, 1)], 0.0)
        self.assertIn("2 knot spacings are ignored by catmull-clark", surf.Status)
        self.assertEqual(surf.Mesh.CountPoints, plain)
        surf.Scheme = "nurss-cubic"
        self.doc.recompute()
        self.assertTrue(surf.isValid(), surf.Status)
        self.assertNotIn("ignored", surf.Status)
        sw.set_knot_spacing(surf, [(0, 1)], None)
        sw.set_sharpness(surf, [(0, 1)], float("inf"))
        self.assertIn("1 sharpness values are ignored by nurss-cubic", surf.Status)
        self.assertIn("use zero knot spacings for creases", surf.Status)
        surf.Scheme = "catmull-clark"
        self.doc.recompute()
        self.assertNotIn("ignored", surf.Status)

    def test_no_python_warning_reaches_the_user(self):
        import warnings
        surf = self.cube("nurss-cubic")
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            sw.set_sharpness(surf, [(0, 1)], float("inf"))
            surf.touch()
            self.doc.recompute()
        self.assertEqual([str(w.message) for w in caught], [])


class TestProgressAndCancel(DocCase):
    def setUp(self):
        super().setUp()
        prefs.set("ProgressPoints", 0)

    def tearDown(self):
        progress.install(None)
        prefs.reset("ProgressPoints")
        super().tearDown()

    def test_cancelled_level_keeps_the_previous_mesh(self):
        pts, faces = primitives.cube(10.0)
        surf = sw.make_subdiv_surface(points=pts, faces=faces, levels=1, doc=self.doc)
        before = surf.Mesh.CountFacets
        cancel = CancelAt(2)
        progress.install(cancel.factory)
        count = progress.cancel_count()
        surf.Levels = 3
        self.doc.recompute()
        self.assertEqual(progress.cancel_count(), count + 1)
        self.assertFalse(surf.isValid())
        self.assertTrue(surf.Status.startswith("Cancelled"), surf.Status)
        self.assertEqual(surf.Mesh.CountFacets, before)
        self.assertEqual(cancel.closed, 1)
        # the previous plan survives the cancel: back at level 1 no new plan is built
        builds = surf.Proxy.plan_builds
        surf.Levels = 1
        self.doc.recompute()
        self.assertTrue(surf.isValid(), surf.Status)
        self.assertEqual(surf.Proxy.plan_builds, builds)
        progress.install(None)
        surf.Levels = 3
        self.doc.recompute()
        self.assertEqual(surf.Mesh.CountFacets, catmull_clark_counts(8, 12, [4] * 6, 3)[1])

    def test_cancelled_brep_keeps_the_previous_shape(self):
        pts, faces = primitives.cube(10.0)
        shp = sw.make_subdiv_shape(points=pts, faces=faces, doc=self.doc, depth=1)
        self.assertTrue(shp.isValid(), shp.Status)
        n_faces = len(shp.Shape.Faces)
        cancel = CancelAt(2)
        progress.install(cancel.factory)
        shp.Depth = 4                          # more faces: the reporter is asked
        self.doc.recompute()
        self.assertTrue(shp.Status.startswith("Cancelled"), shp.Status)
        self.assertEqual(len(shp.Shape.Faces), n_faces)

    def test_tasks_nest_and_count(self):
        cancel = CancelAt(10 ** 9)
        progress.install(cancel.factory)
        with progress.task("outer", 2) as outer:
            with progress.task("inner", 2) as inner:
                self.assertIsNone(inner.reporter)    # one dialog for the outer work
                inner(1)
            outer(1)
        self.assertEqual(cancel.calls, 1)
        before = progress.cancel_count()
        with self.assertRaises(Cancelled):
            with progress.task("stop", 1) as step:
                step.cancelled = True
                step(0)
        self.assertEqual(progress.cancel_count(), before + 1)


class TestPreferences(DocCase):
    def tearDown(self):
        prefs.reset()
        super().tearDown()

    def test_defaults_and_round_trip(self):
        self.assertEqual(prefs.get("PreviewLevel"), 2)
        self.assertEqual(prefs.PATH, "User parameter:BaseApp/Preferences/Mod/SubdivWorkbench")
        prefs.set("PreviewLevel", 4)
        self.assertEqual(FreeCAD.ParamGet(prefs.PATH).GetInt("PreviewLevel"), 4)
        prefs.set("PreviewLevel", 99)                  # clamped on reading
        self.assertEqual(prefs.get("PreviewLevel"), prefs.RANGES["PreviewLevel"][1])
        prefs.set("CreaseColour", prefs.pack_colour((1.0, 0.0, 0.5)))
        self.assertEqual(tuple(round(c, 3) for c in prefs.colour("CreaseColour")),
                         (1.0, 0.0, round(128 / 255, 3)))

    def test_output_limit_and_max_levels_are_read(self):
        pts, faces = primitives.cube(10.0)
        surf = sw.make_subdiv_surface(points=pts, faces=faces, levels=2, doc=self.doc)
        prefs.set("OutputPointLimit", 1000)
        surf.Levels = 4                                 # 1538 points
        self.doc.recompute()
        self.assertFalse(surf.isValid())
        self.assertIn("workbench limit of 1,000", surf.Status)
        prefs.reset("OutputPointLimit")
        prefs.set("MaxLevels", 3)
        other = sw.make_subdiv_surface(points=pts, faces=faces, levels=2, doc=self.doc)
        other.Levels = 5                                # the constraint stops at 3
        self.assertEqual(other.Levels, 3)


    def test_max_levels_refuses_a_new_surface_before_adding_it(self):
        from SubdivWorkbench.core import CageError
        pts, faces = primitives.cube(10.0)
        prefs.set("MaxLevels", 3)
        count = len(self.doc.Objects)
        with self.assertRaisesRegex(CageError, "above the maximum of 3"):
            sw.make_subdiv_surface(points=pts, faces=faces, levels=4, doc=self.doc)
        self.assertEqual(len(self.doc.Objects), count)


class TestRefusedActions(unittest.TestCase):
    """failure.refused: one line per refused action, once, the traceback only when debugging."""

    def setUp(self):
        from unittest import mock
        from SubdivWorkbench.app import failure
        self.lines = []
        console = mock.Mock()
        console.PrintError.side_effect = self.lines.append
        self.patch = mock.patch.object(failure, "FreeCAD", mock.Mock(Console=console))
        self.patch.start()
        self.failure = failure

    def tearDown(self):
        self.patch.stop()
        prefs.reset()

    def test_one_line_once(self):
        exc = ValueError("export to .xyz is not supported; use one of ('obj', 'ply', 'stl')")
        self.assertTrue(self.failure.refused("not written", exc))
        self.assertFalse(self.failure.refused("Export mesh", exc))     # passed on: not again
        self.assertEqual(self.lines, ["SubdivWorkbench: not written: export to .xyz is not "
                                      "supported; use one of ('obj', 'ply', 'stl')\n"])

    def test_internal_errors_name_their_type_and_debug_adds_the_traceback(self):
        try:
            {}["missing"]
        except KeyError as exc:
            self.failure.refused("Import cage", exc)
        self.assertEqual(self.lines, ["SubdivWorkbench: Import cage: KeyError: 'missing'\n"])
        prefs.set("DebugTracebacks", True)
        try:
            {}["again"]
        except KeyError as exc:
            self.failure.refused("Import cage", exc)
        self.assertEqual(len(self.lines), 3)
        self.assertTrue(self.lines[2].startswith("Traceback"), self.lines[2])
        self.assertIn("KeyError: 'again'", self.lines[2])


class TestAnalysisProgress(unittest.TestCase):
    def test_progress_counts_and_cancel_writes_nothing(self):
        from SubdivWorkbench.core import analysis
        calls = []
        folder = tempfile.mkdtemp()
        analysis.report("catmull-clark", folder, valences=[3, 4], plots=False,
                        progress=lambda d, t: calls.append((d, t)))
        self.assertEqual(calls, [(0, 3), (1, 3)])

        def stop(done, total):
            if done == 1:
                raise Cancelled("stop")
        other = tempfile.mkdtemp()
        with self.assertRaises(Cancelled):
            analysis.report("catmull-clark", other, valences=[3, 4, 5], plots=False,
                            progress=stop)
        self.assertEqual(os.listdir(other), [])


if __name__ == "__main__":
    unittest.main()
