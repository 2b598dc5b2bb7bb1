"""The curve and analysis commands in a real FreeCAD window under Xvfb (curve_gui_script.py)."""

import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from test_gui import check_gui_script  # noqa: E402

EXPECTED = ["curve commands registered with icons", "Subdiv_CurveFromSelection, one undo step",
            "Subdiv_AnalyseScheme writes the report"]


class TestCurveGui(unittest.TestCase):
    def test_curve_and_analysis_commands(self):
        check_gui_script(self, "curve_gui_script.py", EXPECTED, shots=False)


if __name__ == "__main__":
    unittest.main()
