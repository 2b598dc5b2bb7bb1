"""The curve and analysis commands in a real FreeCAD window under Xvfb (curve_gui_script.py)."""

import os
import shutil
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from test_gui import run_gui_script  # noqa: E402

EXPECTED = ["curve commands registered with icons", "Subdiv_CurveFromSelection, one undo step",
            "Subdiv_AnalyseScheme writes the report"]


class TestCurveGui(unittest.TestCase):
    def test_curve_and_analysis_commands(self):
        tmp = tempfile.mkdtemp(prefix="subdiv-curve-gui-")
        try:
            results = run_gui_script(os.path.join(HERE, "curve_gui_script.py"),
                                     os.path.join(tmp, "result.json"))
        finally:
            shutil.rmtree(tmp, True)
        failed = {k: v[1].strip().splitlines()[-6:] for k, v in results.items() if not v[0]}
        self.maxDiff = None
        self.assertEqual(failed, {})
        self.assertEqual(sorted(results), sorted(EXPECTED))


if __name__ == "__main__":
    unittest.main()
