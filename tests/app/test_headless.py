"""The README's headless route (plain ``/usr/bin/python3`` + ``SubdivWorkbench.headless``) reaches
what Part, Draft and the B-rep step need, on 0.20.2 and 1.0 (issue 12: on 1.0,
``Part.makeCompound`` needs ``Mod/Part`` on the path and died with exit 1 and no message)."""

import os
import subprocess
import sys
import tempfile
import textwrap

from subdiv_fc_setup import ROOT, make_user_home

from SubdivWorkbench import headless

PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable


def run_plain(code):
    """``code`` in a fresh plain Python whose sys.path has only the checkout added."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "FREECAD_LIB")}
    env["FREECAD_USER_HOME"] = make_user_home(with_workbench=False)
    script = f"import sys\nsys.path.insert(0, {ROOT!r})\n" + textwrap.dedent(code)
    return subprocess.run([PYTHON, "-c", script], env=env, cwd=tempfile.gettempdir(),
                          capture_output=True, text=True, timeout=300)


def test_start_freecad_gives_part_compounds_and_draft():
    run = run_plain("""
        from SubdivWorkbench.headless import start_freecad
        FreeCAD = start_freecad()
        import Part, Draft
        boxes = [Part.makeBox(1, 1, 1), Part.makeBox(1, 1, 1, FreeCAD.Vector(2, 0, 0))]
        c = Part.makeCompound(boxes)
        print("RESULT", len(c.Solids), hasattr(Draft, "make_wire"))
        """)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "RESULT 2 True" in run.stdout, run.stdout + run.stderr


def test_subdiv_shape_and_the_demo_brep_step_headless():
    out = tempfile.mkdtemp(prefix="subdiv-headless-")
    run = run_plain(f"""
        from SubdivWorkbench.app import demo
        FreeCAD = demo._start_freecad()
        import SubdivWorkbench as sw
        from SubdivWorkbench.app import brep_demo, primitives
        doc = FreeCAD.newDocument("Headless")
        pts, faces = primitives.make("cube")
        shp = sw.make_subdiv_shape(points=pts, faces=faces, doc=doc)
        rows = brep_demo.run({out!r}, names=["cube"], schemes=("catmull-clark",))
        print("RESULT", shp.isValid(), shp.Shape.ShapeType, rows[0]["step_faces"],
              rows[0]["brep_faces"])
        """)
    assert run.returncode == 0, run.stdout + run.stderr
    line = next((x for x in run.stdout.splitlines() if x.startswith("RESULT")), "")
    _, valid, kind, step_faces, brep_faces = line.split()
    assert (valid, kind) == ("True", "Solid"), run.stdout + run.stderr
    assert step_faces == brep_faces and int(step_faces) > 0
    assert os.path.getsize(os.path.join(out, "cube.step")) > 1000


def test_module_paths_are_what_freecadcmd_adds(tmp_path):
    for name in ("Part", "Draft", "Start"):
        (tmp_path / "Mod" / name).mkdir(parents=True)
    (tmp_path / "Mod" / "README").write_text("not a module folder")
    (tmp_path / "Ext").mkdir()
    mod = str(tmp_path / "Mod")
    assert headless.module_paths(str(tmp_path)) == [
        os.path.join(mod, "Draft"), os.path.join(mod, "Part"), os.path.join(mod, "Start"), mod,
        str(tmp_path / "Ext")]
