"""Task panels: editing knot spacings / sharpness of cage edges, creating cage primitives.

Each change a panel makes is one undo step (``openTransaction`` / ``commitTransaction``).
``ACTIVE`` holds the panel on screen (tests and macros reach it there).
"""

import math

import FreeCAD
import FreeCADGui
from PySide import QtGui

from ..app import api
from ..app.compat import QT_TRANSLATE_NOOP, translate
from . import icon_path
from .view_surface import stored_edges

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


class EdgePanel:
    """Knot spacings and sharpness of the selected cage edges of a SubdivSurface."""

    def __init__(self, obj):
        global ACTIVE
        self.obj = obj
        self.form = QtGui.QWidget()
        self.form.setWindowTitle(translate("SubdivWorkbench", "Cage edges"))
        self.form.setWindowIcon(QtGui.QIcon(icon_path("EditEdges.svg")))
        layout = QtGui.QVBoxLayout(self.form)
        layout.addWidget(QtGui.QLabel(translate(
            "SubdivWorkbench", "Select edges here or click cage edges in the 3D view.")))
        self.list = QtGui.QListWidget()
        self.list.setSelectionMode(QtGui.QAbstractItemView.ExtendedSelection)
        layout.addWidget(self.list)
        grid = QtGui.QGridLayout()
        self.spacing = _spin(1.0, 0.0, 1e6, 4)
        self.spacing.setToolTip(translate("SubdivWorkbench", "Knot spacing (0 = crease)"))
        self.apply_spacing_button = QtGui.QPushButton(translate("SubdivWorkbench",
                                                                "Set spacing"))
        self.sharpness = _spin(0.0, 0.0, 10.0, 3)
        self.sharpness.setToolTip(translate("SubdivWorkbench", "Crease sharpness"))
        self.infinite = QtGui.QCheckBox(translate("SubdivWorkbench", "Sharp crease (inf)"))
        self.apply_sharpness_button = QtGui.QPushButton(translate("SubdivWorkbench",
                                                                  "Set sharpness"))
        self.reset_button = QtGui.QPushButton(translate("SubdivWorkbench", "Reset to default"))
        grid.addWidget(QtGui.QLabel(translate("SubdivWorkbench", "Knot spacing")), 0, 0)
        grid.addWidget(self.spacing, 0, 1)
        grid.addWidget(self.apply_spacing_button, 0, 2)
        grid.addWidget(QtGui.QLabel(translate("SubdivWorkbench", "Sharpness")), 1, 0)
        grid.addWidget(self.sharpness, 1, 1)
        grid.addWidget(self.apply_sharpness_button, 1, 2)
        grid.addWidget(self.infinite, 2, 1)
        grid.addWidget(self.reset_button, 2, 2)
        layout.addLayout(grid)
        self.apply_spacing_button.clicked.connect(self.apply_spacing)
        self.apply_sharpness_button.clicked.connect(self.apply_sharpness)
        self.reset_button.clicked.connect(self.reset)
        self.list.itemSelectionChanged.connect(self._highlight)
        self.refresh()
        FreeCADGui.Selection.addObserver(self)
        ACTIVE = self

    # ---- list -----------------------------------------------------------------------------------
    def refresh(self):
        keep = set(self.selected_rows())
        self.edges = stored_edges(self.obj)
        knots, sharp = dict(self.obj.KnotSpacings), dict(self.obj.Sharpness)
        self.list.blockSignals(True)
        self.list.clear()
        for k, (i, j) in enumerate(self.edges.tolist()):
            text = f"{k}: {i}-{j}"
            d = [knots.get(f"{i}-{j}"), knots.get(f"{j}-{i}")]
            if any(d):
                text += "   " + translate("SubdivWorkbench", "spacing") + \
                    f" {d[0] or '-'} / {d[1] or '-'}"
            s = sharp.get(f"{i}-{j}")
            if s:
                text += "   " + translate("SubdivWorkbench", "sharpness") + f" {s}"
            item = QtGui.QListWidgetItem(text)
            self.list.addItem(item)
            item.setSelected(k in keep)
        self.list.blockSignals(False)

    def selected_rows(self):
        return sorted(self.list.row(item) for item in self.list.selectedItems())

    def selected_edges(self):
        return [tuple(self.edges[r].tolist()) for r in self.selected_rows()]

    def select_edges(self, ids, add=False):
        if not add:
            self.list.clearSelection()
        for k in ids:
            if 0 <= k < self.list.count():
                self.list.item(k).setSelected(True)

    def _highlight(self):
        vp = getattr(self.obj.ViewObject, "Proxy", None)
        if vp is not None and hasattr(vp, "set_picked"):
            vp.set_picked(self.selected_rows())

    # ---- edits (one undo step each) --------------------------------------------------------------
    def _edit(self, name, fn, *args):
        edges = self.selected_edges()
        if not edges:
            FreeCAD.Console.PrintWarning(translate("SubdivWorkbench", "No cage edges selected")
                                         + "\n")
            return False
        transaction(self.obj.Document, name, fn, self.obj, edges, *args)
        self.refresh()
        return True

    def apply_spacing(self):
        return self._edit(translate("SubdivWorkbench", "Set knot spacing"),
                          api.set_knot_spacing, float(self.spacing.value()))

    def apply_sharpness(self):
        value = math.inf if self.infinite.isChecked() else float(self.sharpness.value())
        return self._edit(translate("SubdivWorkbench", "Set sharpness"), api.set_sharpness,
                          value if value > 0 else None)

    def reset(self):
        def both(obj, edges):
            api.set_knot_spacing(obj, edges, None, recompute=False)
            api.set_sharpness(obj, edges, None)
        return self._edit(translate("SubdivWorkbench", "Reset cage edges"), both)

    # ---- selection observer: CageEdge<n> picked in the 3D view -----------------------------------
    def addSelection(self, doc, obj, sub, pnt):
        if obj == self.obj.Name and str(sub).startswith("CageEdge"):
            try:
                self.select_edges([int(str(sub)[len("CageEdge"):])], add=True)
            except ValueError:
                pass

    def clearSelection(self, doc):
        pass

    # ---- task dialog ------------------------------------------------------------------------------
    def getStandardButtons(self):
        return int(QtGui.QDialogButtonBox.Close)

    def _close(self):
        global ACTIVE
        FreeCADGui.Selection.removeObserver(self)
        ACTIVE = None
        FreeCADGui.ActiveDocument.resetEdit()
        FreeCADGui.Control.closeDialog()
        return True

    def accept(self):
        return self._close()

    def reject(self):
        return self._close()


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
