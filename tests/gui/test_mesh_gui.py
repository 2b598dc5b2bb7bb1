"""*Mesh by deviation* in a real FreeCAD window under Xvfb (mesh_gui_script.py)."""

import os
import shutil
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from test_gui import run_gui_script  # noqa: E402

EXPECTED = ["Subdiv_MeshByDeviation registered with an icon",
            "Subdiv_MeshByDeviation inactive without a B-rep selected"]


class TestMeshGui(unittest.TestCase):
    def test_mesh_by_deviation_command(self):
        tmp = tempfile.mkdtemp(prefix="subdiv-mesh-gui-")
        shots = os.environ.get("SUBDIV_KEEP_SHOTS") or tmp
        try:
            results = run_gui_script(os.path.join(HERE, "mesh_gui_script.py"),
                                     os.path.join(tmp, "result.json"), shots=shots)
        finally:
            shutil.rmtree(tmp, True)
        failed = {k: v[1].strip().splitlines()[-6:] for k, v in results.items() if not v[0]}
        self.maxDiff = None
        self.assertEqual(failed, {})
        self.assertEqual(sorted(results), sorted(EXPECTED))


if __name__ == "__main__":
    unittest.main()
