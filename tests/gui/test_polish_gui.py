"""Issue 11 in a real FreeCAD window under Xvfb (polish_gui_script.py): visible B-rep and curve
results, failures that keep their source and say why in one line, scheme-aware notes and colours,
progress with cancel, the preferences page, the menu, export folders, the primitive panel,
documents that open unmodified."""

import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from test_gui import check_gui_script  # noqa: E402

EXPECTED = [
    "B-rep and curve results are visible, with icons; sources hidden and nested",
    "deleting a B-rep result shows its surface again",
    "a failed surface keeps its source visible and says why in one line",
    "a failed B-rep conversion keeps its surface visible and says why in one line",
    "DebugTracebacks shows the full traceback",
    "ignored values: one note in Status and the report view; colours follow the scheme",
    "long work shows progress; Cancel keeps the previous result",
    "Edit > Preferences > Subdivision shows and saves the preferences",
    "menu: groups with separators, primitives and cage-file sub-menus; distinct icons",
    "export dialogs open in FreeCAD's last-used folder",
    "primitive panel: Quantity fields, scheme choice, tooltips, fits the combo view",
    "panels and commands on a document without undo leave no undo step open",
    "Flat Lines draws the refined quads, not the triangle split",
    "translations in resources/translations are loaded for the user's language",
    "opening a saved document does not mark it modified; results stay visible",
]


class TestPolishGui(unittest.TestCase):
    def test_what_the_user_sees(self):
        check_gui_script(self, "polish_gui_script.py", EXPECTED, timeout=400, tail=8,
                         keep_shots_env="SUBDIV_KEEP_SHOTS")


if __name__ == "__main__":
    unittest.main()
