"""*Mesh by deviation* in a real FreeCAD window under Xvfb (mesh_gui_script.py)."""

import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from test_gui import check_gui_script  # noqa: E402

EXPECTED = ["Subdiv_MeshByDeviation registered with an icon",
            "Subdiv_MeshByDeviation inactive without a B-rep selected"]


class TestMeshGui(unittest.TestCase):
    def test_mesh_by_deviation_command(self):
        check_gui_script(self, "mesh_gui_script.py", EXPECTED,
                         keep_shots_env="SUBDIV_KEEP_SHOTS")


if __name__ == "__main__":
    unittest.main()
