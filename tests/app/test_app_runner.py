"""FreeCAD's own runner finds and passes the document tests (Init.py registers them)."""

import os
import subprocess
import unittest

from subdiv_fc_setup import make_user_home

FREECADCMD = os.environ.get("FREECADCMD", "/usr/bin/freecadcmd")


class TestFreecadcmd(unittest.TestCase):
    def test_freecadcmd_t_runs_the_registered_tests(self):
        env = dict(os.environ, FREECAD_USER_HOME=make_user_home())
        env.pop("PYTHONPATH", None)
        run = subprocess.run([FREECADCMD, "-t", "TestSubdivWorkbenchApp"], env=env, cwd="/",
                             capture_output=True, text=True, timeout=300)
        out = run.stdout + run.stderr
        self.assertEqual(run.returncode, 0, out[-3000:])
        ran = [line for line in out.splitlines() if line.startswith("Ran ")]
        self.assertTrue(ran, out[-3000:])
        self.assertGreaterEqual(int(ran[-1].split()[1]), 30, ran)
        self.assertIn("OK", out)
