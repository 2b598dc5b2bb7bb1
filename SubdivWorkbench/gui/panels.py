"""Task panels: creating cage primitives (the cage edit panel is in :mod:`.cage_editor_panel`).

Each change a panel makes is one undo step (``openTransaction`` / ``commitTransaction``).
``ACTIVE`` holds the panel on screen (tests and macros reach it there).
"""

import FreeCAD
import FreeCADGui
from PySide import QtGui

from ..app import api, failure
from ..app.compat import QT_TRANSLATE_NOOP, open_transaction, translate
from . import icon_path
from .cage_editor_panel import CageEditPanel as EdgePanel  # noqa: F401 - the old panel's name

#: the panel currently shown, or None
ACTIVE = None


def transaction(document, name, fn, *args, **kwargs):
    """Run ``fn`` as one undo step; on failure abort it, report it in one line (then re-raise).
    Inside a step already open the changes join that one; a document without undo gets none
    (:func:`.compat.open_transaction`)."""
    own = open_transaction(document, name)
    try:
        result = fn(*args, **kwargs)
    except Exception as exc:
        if own:
            document.abortTransaction()
        failure.refused(name, exc)          # one line (app/failure.py), once
        raise
    if own:
        document.commitTransaction()
    return result


def _spin(value, lo, hi, decimals=3, step=0.1):
    box = QtGui.QDoubleSpinBox()
    box.setRange(lo, hi)
    box.setDecimals(decimals)
    box.setSingleStep(step)
    box.setValue(value)
    return box


#: parameters per primitive: (name, label, default, minimum, maximum, is integer, tooltip);
#: lengths (not integer) are Quantity fields in mm
_N = QT_TRANSLATE_NOOP
PRIMITIVE_PARAMS = {
    "cube": [("size", _N("SubdivWorkbench", "Size"), 10.0, 1e-6, 1e6, False,
              _N("SubdivWorkbench", "Edge length of the cube cage")),
             ("divisions", _N("SubdivWorkbench", "Divisions"), 1, 1, 50, True,
              _N("SubdivWorkbench", "Quads along each edge of a side"))],
    "cylinder": [("radius", _N("SubdivWorkbench", "Radius"), 5.0, 1e-6, 1e6, False,
                  _N("SubdivWorkbench", "Radius of the cage's rings")),
                 ("height", _N("SubdivWorkbench", "Height"), 10.0, 1e-6, 1e6, False,
                  _N("SubdivWorkbench", "Height along z")),
                 ("sides", _N("SubdivWorkbench", "Sides"), 8, 3, 200, True,
                  _N("SubdivWorkbench", "Quads around the axis (the caps are n-gons)")),
                 ("segments", _N("SubdivWorkbench", "Segments"), 1, 1, 200, True,
                  _N("SubdivWorkbench", "Quads along the axis"))],
    "torus": [("major_radius", _N("SubdivWorkbench", "Major radius"), 10.0, 1e-6, 1e6, False,
               _N("SubdivWorkbench", "Distance from the axis to the tube centre")),
              ("minor_radius", _N("SubdivWorkbench", "Minor radius"), 3.0, 1e-6, 1e6, False,
               _N("SubdivWorkbench", "Radius of the tube (below the major radius)")),
              ("sides", _N("SubdivWorkbench", "Sides"), 8, 3, 200, True,
               _N("SubdivWorkbench", "Quads around the axis")),
              ("rings", _N("SubdivWorkbench", "Rings"), 4, 3, 200, True,
               _N("SubdivWorkbench", "Quads around the tube"))],
    "plane": [("width", _N("SubdivWorkbench", "Width"), 10.0, 1e-6, 1e6, False,
               _N("SubdivWorkbench", "Size along x")),
              ("length", _N("SubdivWorkbench", "Length"), 10.0, 1e-6, 1e6, False,
               _N("SubdivWorkbench", "Size along y")),
              ("nx", _N("SubdivWorkbench", "Quads along x"), 4, 1, 200, True,
               _N("SubdivWorkbench", "Number of quads along x")),
              ("ny", _N("SubdivWorkbench", "Quads along y"), 4, 1, 200, True,
               _N("SubdivWorkbench", "Number of quads along y"))],
}


def _length_field(value, lo, hi):
    """A ``Gui::QuantitySpinBox`` in mm (units and expressions, as FreeCAD's own panels); a
    plain spin box where the GUI cannot make one."""
    box = FreeCADGui.UiLoader().createWidget("Gui::QuantitySpinBox")
    if box is None:
        return _spin(value, lo, hi, 3, 1.0)
    box.setProperty("unit", "mm")
    box.setProperty("minimum", lo)
    box.setProperty("maximum", hi)
    box.setProperty("rawValue", float(value))
    return box


class PrimitivePanel:
    """Counts, sizes and scheme of a cage primitive; OK creates the SubdivSurface (one undo
    step). New surfaces start with the scheme and levels of the preferences."""

    def __init__(self, kind):
        global ACTIVE
        from ..app import preferences
        from ..core import available_schemes
        self.kind = kind
        self.created = None
        self.form = QtGui.QWidget()
        self.form.setWindowTitle(translate("SubdivWorkbench", "Cage primitive") + f": {kind}")
        self.form.setWindowIcon(QtGui.QIcon(icon_path(f"Cage{kind.capitalize()}.svg")))
        layout = QtGui.QFormLayout(self.form)
        self.fields = {}
        for name, label, default, lo, hi, integer, tip in PRIMITIVE_PARAMS[kind]:
            if integer:
                box = QtGui.QSpinBox()
                box.setRange(lo, hi)
                box.setValue(default)
            else:
                box = _length_field(default, lo, hi)
            box.setToolTip(translate("SubdivWorkbench", tip))
            layout.addRow(translate("SubdivWorkbench", label), box)
            self.fields[name] = box
        self.scheme = QtGui.QComboBox()
        self.scheme.addItems(available_schemes())
        self.scheme.setCurrentIndex(max(self.scheme.findText(preferences.get("DefaultScheme")),
                                        0))
        self.scheme.setToolTip(translate("SubdivWorkbench", "Subdivision scheme (loop needs "
                                         "triangles; NURSS schemes read knot spacings)"))
        layout.addRow(translate("SubdivWorkbench", "Scheme"), self.scheme)
        self.levels = QtGui.QSpinBox()
        self.levels.setRange(0, preferences.max_levels())
        self.levels.setValue(min(preferences.get("DefaultLevels"), preferences.max_levels()))
        self.levels.setToolTip(translate("SubdivWorkbench", "Subdivision levels"))
        layout.addRow(translate("SubdivWorkbench", "Levels"), self.levels)
        ACTIVE = self

    def set_values(self, **values):
        for name, value in values.items():
            if name == "levels":
                self.levels.setValue(int(value))
            elif name == "scheme":
                self.scheme.setCurrentIndex(self.scheme.findText(value))
            elif isinstance(self.fields[name], QtGui.QAbstractSpinBox) and \
                    self.fields[name].property("rawValue") is None:
                self.fields[name].setValue(value)
            else:
                self.fields[name].setProperty("rawValue", float(value))

    def params(self):
        out = {}
        for name, box in self.fields.items():
            raw = box.property("rawValue")
            out[name] = float(raw) if raw is not None else box.value()
        return out

    def accept(self):
        global ACTIVE
        doc = FreeCAD.ActiveDocument or FreeCAD.newDocument()
        self.created = transaction(doc, translate("SubdivWorkbench", "Create cage primitive"),
                                   api.make_cage_primitive, self.kind, doc=doc,
                                   scheme=self.scheme.currentText(),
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
