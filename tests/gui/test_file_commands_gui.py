"""Import cage / Export cage / Detach cage from source in a real FreeCAD window under Xvfb
(see file_commands_gui_script.py)."""

import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from test_gui import check_gui_script  # noqa: E402

EXPECTED = ["commands registered with icons, in the workbench",
            "Import cage: a surface with the file's polygons and tags, one undo step",
            "Export cage writes the tags back",
            "Detach cage from source: link removed, surface unchanged, one undo step"]


class TestFileCommands(unittest.TestCase):
    def test_import_export_detach(self):
        check_gui_script(self, "file_commands_gui_script.py", EXPECTED,
                         keep_shots_env="SUBDIV_KEEP_SHOTS")


if __name__ == "__main__":
    unittest.main()
