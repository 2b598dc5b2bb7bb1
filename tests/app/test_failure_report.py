"""A failed recompute says why in one line on FreeCAD's console, without FreeCAD's traceback of
the exception ``execute`` raises, and the object is still marked invalid (issue 11, item 5).

What FreeCAD prints only shows in ``freecadcmd`` (plain Python has no console observer), so the
script runs there; the GUI test (tests/gui/polish_gui_script.py) reads the report view."""

import os
import re
import subprocess
import tempfile
import textwrap
import unittest

from subdiv_fc_setup import make_user_home

FREECADCMD = os.environ.get("FREECADCMD", "/usr/bin/freecadcmd")

SCRIPT = textwrap.dedent("""
    import FreeCAD, Part
    import SubdivWorkbench as sw
    from SubdivWorkbench.app import failure, preferences as prefs
    say = FreeCAD.Console.PrintError      # the stream errors go to: keeps the order
    doc = FreeCAD.newDocument("Failing")
    pts = [(0, 0, 0), (10, 0, 0), (10, 10, 0), (0, 10, 0)]
    good = sw.make_subdiv_surface(points=pts, faces=[(0, 1, 2, 3)], levels=2, doc=doc)
    facets = good.Mesh.CountFacets
    sphere = doc.addObject("Part::Sphere", "Sphere")
    doc.recompute()
    say("STEP make\\n")
    surf = sw.make_subdiv_surface(source=sphere, doc=doc)
    say(f"STATE {surf.isValid()} {'Invalid' in surf.State} {failure.silenced()}\\n")
    say("STEP object\\n")
    surf.touch()
    surf.recompute()
    say("STEP document\\n")
    surf.touch()
    doc.recompute()
    say("STEP after\\n")
    FreeCAD.Console.PrintError("an error printed after the failures\\n")
    say("STEP kept\\n")
    good.Scheme = "loop"            # a quad cage: loop refuses it; the mesh is kept
    doc.recompute()
    say(f"KEPT {good.isValid()} {good.Mesh.CountFacets == facets} {good.Status!r}\\n")
    say("STEP others\\n")
    shape = sw.make_subdiv_shape(points=pts, faces=[(0, 1, 2, 3)], doc=doc, solid=False)
    curve = sw.make_subdiv_curve(points=pts, doc=doc)
    say(f"MADE {shape.isValid()} {curve.isValid()}\\n")
    shape.Tolerance = -1.0          # not a distance: refused at recompute
    curve.Points = [FreeCAD.Vector(0, 0, 0)]      # one point is no curve
    doc.recompute()
    say(f"OTHERS {shape.isValid()} {curve.isValid()} {shape.Shape.isNull()} "
        f"{curve.Shape.isNull()}\\n")
    doc.removeObject(shape.Name)
    doc.removeObject(curve.Name)
    say("STEP debug\\n")
    prefs.set("DebugTracebacks", True)
    good.touch()
    doc.recompute()
    prefs.reset("DebugTracebacks")
    say("STEP end\\n")
""")


def run_script():
    folder = tempfile.mkdtemp(prefix="subdiv-failure-")
    path = os.path.join(folder, "failing.py")
    with open(path, "w") as f:
        f.write(SCRIPT)
    env = dict(os.environ, FREECAD_USER_HOME=make_user_home())
    env.pop("PYTHONPATH", None)
    run = subprocess.run([FREECADCMD, path], env=env, cwd="/", capture_output=True, text=True,
                         timeout=300)
    out = run.stderr
    steps, name = {}, None
    # freecadcmd's progress ("Recompute......", "(50 %)") shares lines with messages, split
    # by tabs and carriage returns
    for line in re.split(r"[\r\n\t]+", out):
        line = line.strip()
        if line.startswith("STEP "):
            name = line.split()[1]
            steps[name] = []
        elif name and line and not re.fullmatch(r"Recompute\.*|\(\d+ %\)", line):
            steps[name].append(line)
    return out, steps


class TestOneLinePerFailure(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.out, cls.steps = run_script()

    def lines(self, step):
        self.assertIn(step, self.steps, self.out[-3000:])
        # FreeCAD 0.20.2's own note after a failed document recompute is not ours to drop
        return [ln for ln in self.steps[step]
                if ln != "Recompute failed! Please check report view."]

    def test_each_failure_is_one_line_without_traceback(self):
        why = ("SubdivSurface001: recompute failed: the shape is not a polygon cage; curved faces "
               "cannot be a cage (a cage needs planar polygon faces): Face1")
        make = self.lines("make")
        self.assertEqual(make[:1], [why], self.out[-3000:])
        self.assertEqual(make[1:], ["STATE False True False"], self.out[-3000:])
        self.assertEqual(self.lines("object"), [why])
        self.assertEqual(self.lines("document"), [why])
        seen = [ln for s in ("make", "object", "document", "kept", "others")
                for ln in self.steps[s]]
        self.assertFalse([ln for ln in seen if "Traceback" in ln or "File " in ln], seen)

    def test_b_rep_shapes_and_curves_too(self):
        lines = self.lines("others")
        # the surfaces that failed above fail again at each document recompute (one line each
        # time: FreeCAD recomputes an invalid object until it computes)
        again = [ln for ln in lines if ln.startswith(("SubdivSurface: ", "SubdivSurface001: "))]
        rest = [ln for ln in lines if ln not in again]
        self.assertEqual(len(again), 6, lines)
        self.assertEqual(rest[0], "MADE True True", lines)
        self.assertEqual(sorted(ln.split(": ")[0:2] for ln in rest[1:-1]),
                         [["SubdivCurve", "recompute failed"], ["SubdivShape", "recompute failed"]],
                         lines)
        self.assertIn("Tolerance must be a distance", "".join(rest))
        self.assertEqual(rest[-1], "OTHERS False False False False", lines)

    def test_errors_show_again_afterwards(self):
        self.assertEqual(self.lines("after"), ["an error printed after the failures"])

    def test_a_failure_keeps_the_previous_mesh_and_marks_the_object(self):
        kept = self.lines("kept")         # the sphere's surface fails again too
        self.assertEqual(len(kept), 3, kept)
        self.assertEqual(sorted(ln.split(":")[0] for ln in kept[:2]),
                         ["SubdivSurface", "SubdivSurface001"], kept)
        self.assertIn("SubdivSurface: recompute failed: Loop subdivision needs a triangle cage",
                      "".join(kept))
        self.assertTrue(kept[2].startswith("KEPT False True \"Error: Loop"), kept)

    def test_the_debug_preference_shows_the_whole_traceback(self):
        text = "\n".join(self.steps.get("debug", []))
        self.assertIn("Traceback", text, self.out[-3000:])
        self.assertIn("build_cage", text)


if __name__ == "__main__":
    unittest.main()
