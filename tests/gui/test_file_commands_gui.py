"""Import cage / Export cage / Detach cage from source in a real FreeCAD window under Xvfb
(see file_commands_gui_script.py)."""

import os
import shutil
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from test_gui import run_gui_script  # noqa: E402

EXPECTED = ["commands registered with icons, in the workbench",
            "Import cage: a surface with the file's polygons and tags, one undo step",
            "Export cage writes the tags back",
            "Detach cage from source: link removed, surface unchanged, one undo step"]


class TestFileCommands(unittest.TestCase):
    def test_import_export_detach(self):
        tmp = tempfile.mkdtemp(prefix="subdiv-gui-files-")
        shots = os.environ.get("SUBDIV_KEEP_SHOTS") or tmp
        try:
            results = run_gui_script(os.path.join(HERE, "file_commands_gui_script.py"),
                                     os.path.join(tmp, "result.json"), shots=shots)
        finally:
            shutil.rmtree(tmp, True)
        failed = {k: v[1].strip().splitlines()[-6:] for k, v in results.items() if not v[0]}
        self.maxDiff = None
        self.assertEqual(failed, {})
        self.assertEqual(sorted(results), sorted(EXPECTED))


if __name__ == "__main__":
    unittest.main()
