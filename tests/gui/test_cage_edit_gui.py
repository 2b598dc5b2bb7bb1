"""The cage edit mode in a real FreeCAD window under Xvfb, driven by real mouse events
(cage_edit_gui_script.py). ``SUBDIV_GUI_SHOTS=<folder>`` keeps the screenshots of each step."""

import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from test_gui import check_gui_script  # noqa: E402

EXPECTED = [
    "edit mode: double-click in the tree; cage overlay over the surface, panel open",
    "click a vertex selects exactly Vertex<k> (numbered from 1)",
    "click an edge selects exactly Edge<k>",
    "click a face selects exactly Face<k>",
    "Ctrl-click adds and removes",
    "pre-selection highlight on hover",
    "box selection selects the vertices inside the rectangle",
    "lasso selection selects the vertices inside the drawn path",
    "dragging a vertex moves exactly that point; surface follows live; undo restores",
    "xdotool: click a vertex and drag its dragger at once (events from the X server)",
    "a click on the dragger keeps the selection and moves nothing",
    "typed move with units: one undo step",
    "scale / rotate about the centroid from the panel: one undo step",
    "extrude / loop cut / delete through the panel buttons: counts, edge values kept",
    "inset / split edge / merge through the panel buttons: counts, edge values kept",
    "a refused operation says why and changes nothing",
    "panel fits the default combo view (264 px) and keeps in step after undo",
    "corner sharpness on a vertex and a hole on a face from the panel",
    "attributes follow the scheme",
    "close the panel: edit mode ends",
    "a Source-linked surface: detach from the panel, then the cage moves",
]


class TestCageEditGui(unittest.TestCase):
    def test_cage_edit_mode(self):
        check_gui_script(self, "cage_edit_gui_script.py", EXPECTED,
                         keep_shots_env="SUBDIV_GUI_SHOTS", timeout=400)


if __name__ == "__main__":
    unittest.main()
