"""GUI checks in a real FreeCAD window under Xvfb (see gui_script.py; FREECAD.md explains why
the result goes through a file)."""

import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "app"))
from subdiv_fc_setup import make_user_home  # noqa: E402

FREECAD = os.environ.get("FREECAD_GUI", "/usr/bin/freecad")
EXPECTED = ["workbench activates", "commands registered with icons",
            "Subdiv_SurfaceFromSelection", "Subdiv_CageCube", "Subdiv_CageCylinder",
            "Subdiv_CageTorus", "Subdiv_CagePlane", "Subdiv_LevelUp / LevelDown, one undo step each",
            "Subdiv_ToggleCage", "Subdiv_ToMesh", "Subdiv_Export",
            "Subdiv_EditEdges panel changes sharpness and spacing", "screenshot"]


def run_gui_script(script, result, shots=None, timeout=240):
    """Run ``script`` inside ``freecad`` under xvfb-run; return the JSON it wrote."""
    env = dict(os.environ, FREECAD_USER_HOME=make_user_home(), SUBDIV_GUI_RESULT=result,
               QTWEBENGINE_CHROMIUM_FLAGS="--no-sandbox")
    if shots:
        env["SUBDIV_GUI_SHOTS"] = shots
    env.pop("PYTHONPATH", None)
    run = subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24", FREECAD, script],
                         env=env, capture_output=True, text=True, timeout=timeout, cwd="/")
    if not os.path.exists(result):
        raise AssertionError("no result file; FreeCAD said:\n" + (run.stdout + run.stderr)[-4000:])
    with open(result) as f:
        return json.load(f)


def check_gui_script(case, script, expected, shots=True, keep_shots_env=None, timeout=240,
                     tail=6):
    """Run ``script`` (in this folder) under Xvfb and assert, on the unittest ``case``, that every
    check passed and that the checks are ``expected``. Screenshots go to a temporary folder, or
    to the folder named by the environment variable ``keep_shots_env`` when it is set."""
    tmp = tempfile.mkdtemp(prefix="subdiv-gui-")
    folder = (os.environ.get(keep_shots_env) if keep_shots_env else None) or tmp
    os.makedirs(folder, exist_ok=True)
    try:
        results = run_gui_script(os.path.join(HERE, script), os.path.join(tmp, "result.json"),
                                 shots=folder if shots else None, timeout=timeout)
    finally:
        shutil.rmtree(tmp, True)
    failed = {k: v[1].strip().splitlines()[-tail:] for k, v in results.items() if not v[0]}
    case.maxDiff = None
    case.assertEqual(failed, {})
    case.assertEqual(sorted(results), sorted(expected))


class TestGui(unittest.TestCase):
    def test_workbench_commands_and_panels(self):
        check_gui_script(self, "gui_script.py", EXPECTED)


if __name__ == "__main__":
    unittest.main()
