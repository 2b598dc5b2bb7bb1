"""Edit -> Preferences -> Subdivision: the workbench's preferences (names and defaults in
:mod:`SubdivWorkbench.app.preferences`). A Python page (``form``, ``loadSettings``,
``saveSettings``), which FreeCAD 0.20 and 1.x both accept in ``FreeCADGui.addPreferencePage``."""

from PySide import QtGui

from ..app import preferences as prefs
from ..app.compat import QT_TRANSLATE_NOOP, translate

GROUP = "Subdivision"        # the page's group in the preferences dialog (icon
#                              preferences-subdivision.svg on the icon path)

#: (preference, label) in the order shown, by box
LAYOUT = (
    (QT_TRANSLATE_NOOP("SubdivWorkbench", "New surfaces"), (
        ("DefaultScheme", QT_TRANSLATE_NOOP("SubdivWorkbench", "Scheme")),
        ("DefaultLevels", QT_TRANSLATE_NOOP("SubdivWorkbench", "Levels")),
        ("DefaultBoundary", QT_TRANSLATE_NOOP("SubdivWorkbench", "Boundary mode")),
        ("BrepDepth", QT_TRANSLATE_NOOP("SubdivWorkbench", "B-rep depth")))),
    (QT_TRANSLATE_NOOP("SubdivWorkbench", "Limits"), (
        ("MaxLevels", QT_TRANSLATE_NOOP("SubdivWorkbench", "Maximum level")),
        ("OutputPointLimit", QT_TRANSLATE_NOOP("SubdivWorkbench", "Output point limit")),
        ("PreviewLevel", QT_TRANSLATE_NOOP("SubdivWorkbench", "Preview level (live editing)")),
        ("ProgressPoints", QT_TRANSLATE_NOOP("SubdivWorkbench",
                                             "Progress dialog above (points)")))),
    (QT_TRANSLATE_NOOP("SubdivWorkbench", "Display"), (
        ("CageColour", QT_TRANSLATE_NOOP("SubdivWorkbench", "Cage colour")),
        ("CreaseColour", QT_TRANSLATE_NOOP("SubdivWorkbench", "Crease colour")))),
    (QT_TRANSLATE_NOOP("SubdivWorkbench", "Errors"), (
        ("DebugTracebacks", QT_TRANSLATE_NOOP("SubdivWorkbench",
                                              "Python tracebacks of failed recomputes")),)),
)



def _schemes():
    from ..core import available_schemes        # numpy: only when the page is shown
    return available_schemes()


def _boundary_modes():
    from ..core import BOUNDARY_MODES
    return list(BOUNDARY_MODES)


CHOICES = {"DefaultScheme": _schemes, "DefaultBoundary": _boundary_modes}


class ColourButton(QtGui.QPushButton):
    """A button showing a colour; a click opens the colour dialog."""

    def __init__(self):
        super().__init__()
        self.rgb = (0.0, 0.0, 0.0)
        self.clicked.connect(self._choose)

    def set_rgb(self, rgb):
        self.rgb = tuple(rgb)
        r, g, b = (int(round(c * 255)) for c in self.rgb)
        self.setStyleSheet(f"background-color: rgb({r}, {g}, {b})")

    def _choose(self):
        colour = QtGui.QColorDialog.getColor(QtGui.QColor.fromRgbF(*self.rgb), self)
        if colour.isValid():
            self.set_rgb((colour.redF(), colour.greenF(), colour.blueF()))


class PreferencesPage:
    def __init__(self, parent=None):
        self.form = QtGui.QWidget(parent)
        self.form.setWindowTitle(translate("SubdivWorkbench", "Subdivision"))
        outer = QtGui.QVBoxLayout(self.form)
        self.widgets = {}
        for title, rows in LAYOUT:
            box = QtGui.QGroupBox(translate("SubdivWorkbench", title))
            form = QtGui.QFormLayout(box)
            for name, label in rows:
                widget = self._widget(name)
                widget.setObjectName(name)
                widget.setToolTip(translate("SubdivWorkbench", prefs.DEFAULTS[name][2]))
                self.widgets[name] = widget
                form.addRow(translate("SubdivWorkbench", label), widget)
            outer.addWidget(box)
        outer.addStretch(1)

    def _widget(self, name):
        kind, default, _tip = prefs.DEFAULTS[name]
        if name in CHOICES:
            box = QtGui.QComboBox()
            box.addItems(list(CHOICES[name]()))
            return box
        if kind == "Bool":
            return QtGui.QCheckBox()
        if kind == "Unsigned":
            return ColourButton()
        box = QtGui.QSpinBox()
        lo, hi = prefs.RANGES.get(name, (0, 2 ** 31 - 1))
        box.setRange(lo, hi)
        if hi > 100_000:
            box.setSingleStep(100_000)
            box.setGroupSeparatorShown(True)
        return box

    def loadSettings(self):      # noqa: N802 - FreeCAD's names
        for name, widget in self.widgets.items():
            value = prefs.get(name)
            if isinstance(widget, QtGui.QComboBox):
                i = widget.findText(str(value))
                widget.setCurrentIndex(max(i, 0))
            elif isinstance(widget, QtGui.QCheckBox):
                widget.setChecked(bool(value))
            elif isinstance(widget, ColourButton):
                widget.set_rgb(prefs.colour(name))
            else:
                widget.setValue(int(value))

    def saveSettings(self):      # noqa: N802
        for name, widget in self.widgets.items():
            if isinstance(widget, QtGui.QComboBox):
                prefs.set(name, widget.currentText())
            elif isinstance(widget, QtGui.QCheckBox):
                prefs.set(name, bool(widget.isChecked()))
            elif isinstance(widget, ColourButton):
                prefs.set(name, prefs.pack_colour(widget.rgb))
            else:
                prefs.set(name, int(widget.value()))


def register():
    import FreeCADGui
    FreeCADGui.addPreferencePage(PreferencesPage, GROUP)
