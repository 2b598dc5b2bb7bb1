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


class TestOpenTransaction(unittest.TestCase):
    def setUp(self):
        self.quiet = FreeCAD.newDocument("NoUndo")
        self.quiet.UndoMode = 0
        self.kept = FreeCAD.newDocument("WithUndo")
        self.kept.UndoMode = 1

    def tearDown(self):
        for doc in (self.quiet, self.kept):
            doc.abortTransaction()
            FreeCAD.closeDocument(doc.Name)

    def test_no_step_on_a_document_without_undo(self):
        self.assertFalse(compat.open_transaction(self.quiet, "Step on a document without undo"))
        self.quiet.addObject("App::FeaturePython", "X")
        self.assertIsNone(FreeCAD.getActiveTransaction())
        # the next document with undo records its own step, not into the other one's
        self.assertTrue(compat.open_transaction(self.kept, "Own step"))
        self.kept.addObject("App::FeaturePython", "Y")
        self.kept.commitTransaction()
        self.assertEqual(self.kept.UndoNames, ["Own step"])
        self.assertIsNone(FreeCAD.getActiveTransaction())

    def test_a_step_open_already_is_joined(self):
        self.kept.openTransaction("Outer")
        self.assertFalse(compat.open_transaction(self.kept, "Inner"))
        self.kept.addObject("App::FeaturePython", "Y")
        self.kept.commitTransaction()
        self.assertEqual(self.kept.UndoNames, ["Outer"])
