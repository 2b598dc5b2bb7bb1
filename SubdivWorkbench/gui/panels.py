"""Task panels: creating cage primitives (the cage edit panel is in :mod:`.cage_editor_panel`).

Each change a panel makes is one undo step (``openTransaction`` / ``commitTransaction``).
``ACTIVE`` holds the panel on screen (tests and macros reach it there).
"""

import FreeCAD
import FreeCADGui
from PySide import QtGui

from ..app import api
from ..app.compat import translate
from . import icon_path
from .cage_editor_panel import CageEditPanel as EdgePanel  # noqa: F401 - the old panel's name

#: the panel currently shown, or None
ACTIVE = None


def transaction(document, name, fn, *args, **kwargs):
    """Run ``fn`` as one undo step; on failure abort it and report (then re-raise)."""
    document.openTransaction(name)
    try:
        result = fn(*args, **kwargs)
    except Exception as exc:
        document.abortTransaction()
        FreeCAD.Console.PrintError(f"SubdivWorkbench: {name}: {exc}\n")
        raise
    document.commitTransaction()
    return result


def _spin(value, lo, hi, decimals=3, step=0.1):
    box = QtGui.QDoubleSpinBox()
    box.setRange(lo, hi)
    box.setDecimals(decimals)
    box.setSingleStep(step)
    box.setValue(value)
    return box


#: parameters per primitive: (name, label, default, minimum, maximum, is integer)
PRIMITIVE_PARAMS = {
    "cube": [("size", "Size", 10.0, 1e-6, 1e6, False), ("divisions", "Divisions", 1, 1, 50, True)],
    "cylinder": [("radius", "Radius", 5.0, 1e-6, 1e6, False),
                 ("height", "Height", 10.0, 1e-6, 1e6, False),
                 ("sides", "Sides", 8, 3, 200, True), ("segments", "Segments", 1, 1, 100, True)],
    "torus": [("major_radius", "Major radius", 10.0, 1e-6, 1e6, False),
              ("minor_radius", "Minor radius", 3.0, 1e-6, 1e6, False),
              ("sides", "Sides", 8, 3, 200, True), ("rings", "Rings", 4, 3, 200, True)],
    "plane": [("width", "Width", 10.0, 1e-6, 1e6, False),
              ("length", "Length", 10.0, 1e-6, 1e6, False),
              ("nx", "Quads along x", 4, 1, 200, True), ("ny", "Quads along y", 4, 1, 200, True)],
}


class PrimitivePanel:
    """Counts and sizes of a cage primitive; OK creates the SubdivSurface (one undo step)."""

    def __init__(self, kind):
        global ACTIVE
        self.kind = kind
        self.created = None
        self.form = QtGui.QWidget()
        self.form.setWindowTitle(translate("SubdivWorkbench", "Cage primitive") + f": {kind}")
        self.form.setWindowIcon(QtGui.QIcon(icon_path(f"Cage{kind.capitalize()}.svg")))
        layout = QtGui.QFormLayout(self.form)
        self.fields = {}
        for name, label, default, lo, hi, integer in PRIMITIVE_PARAMS[kind]:
            if integer:
                box = QtGui.QSpinBox()
                box.setRange(lo, hi)
                box.setValue(default)
            else:
                box = _spin(default, lo, hi, 3, 1.0)
            layout.addRow(translate("SubdivWorkbench", label), box)
            self.fields[name] = box
        self.levels = QtGui.QSpinBox()
        self.levels.setRange(0, 8)
        self.levels.setValue(3)
        layout.addRow(translate("SubdivWorkbench", "Levels"), self.levels)
        ACTIVE = self

    def set_values(self, **values):
        for name, value in values.items():
            if name == "levels":
                self.levels.setValue(int(value))
            else:
                self.fields[name].setValue(value)

    def params(self):
        return {name: box.value() for name, box in self.fields.items()}

    def accept(self):
        global ACTIVE
        doc = FreeCAD.ActiveDocument or FreeCAD.newDocument()
        self.created = transaction(doc, translate("SubdivWorkbench", "Create cage primitive"),
                                   api.make_cage_primitive, self.kind, doc=doc,
                                   levels=self.levels.value(), **self.params())
        ACTIVE = None
        FreeCADGui.Control.closeDialog()
        if FreeCADGui.ActiveDocument is not None:
            FreeCADGui.SendMsgToActiveView("ViewFit")
        return True

    def reject(self):
        global ACTIVE
        ACTIVE = None
        FreeCADGui.Control.closeDialog()
        return True

