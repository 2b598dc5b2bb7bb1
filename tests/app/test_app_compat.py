"""What :mod:`SubdivWorkbench.app.compat` offers works on this FreeCAD version (the suite runs on
0.20.2 and on 1.0: ``make test`` and ``make test-freecad1``)."""

import unittest

import FreeCAD

from SubdivWorkbench.app import compat
from SubdivWorkbench.app.surface import SubdivSurface


class TestCompat(unittest.TestCase):
    def test_translate_without_a_translator_gives_the_text(self):
        self.assertEqual(compat.translate("SubdivWorkbench", "Subdividing"), "Subdividing")
        self.assertEqual(compat.QT_TRANSLATE_NOOP("App::Property", "Cage points"), "Cage points")

    def test_gui_up_is_false_headless(self):
        self.assertIs(compat.gui_up(), bool(FreeCAD.GuiUp))
        if not FreeCAD.GuiUp:
            self.assertFalse(compat.gui_up())

    def test_proxy_state_under_both_names(self):
        """0.20.2 calls __getstate__/__setstate__, 1.x dumps/loads: the same methods."""
        self.assertIs(SubdivSurface.__getstate__, SubdivSurface.dumps)
        self.assertIs(SubdivSurface.__setstate__, SubdivSurface.loads)
