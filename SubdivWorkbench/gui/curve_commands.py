"""Commands of the subdivision curves and of the scheme analysis (registered on import;
``COMMANDS`` lists them in toolbar order; :func:`SubdivWorkbench.gui.collect_commands` loads this
module).

- ``Subdiv_CurveFromSelection``: a SubdivCurve on each selected Draft wire, sketch polygon or
  other one-wire shape (one undo step).
- ``Subdiv_AnalyseScheme``: the eigen-analysis report of a scheme for valences 3-12 (or of the
  uniform B-spline curves), written to a folder of the user data directory; the table goes to the
  report view and the plots open as images.
"""

import os

import FreeCAD
import FreeCADGui

from ..app.compat import QT_TRANSLATE_NOOP, translate
from ..app.curve import make_subdiv_curve
from . import icon_path
from .panels import transaction

CURVES = "uniform B-spline curves"


def has_one_wire(obj):
    shape = getattr(obj, "Shape", None)
    return shape is not None and not shape.isNull() and len(shape.Wires) == 1


def ask_scheme(choices):
    """The scheme to analyse (a list dialog; tests replace this function)."""
    from PySide import QtGui
    item, ok = QtGui.QInputDialog.getItem(
        FreeCADGui.getMainWindow(), translate("Subdiv_AnalyseScheme", "Scheme analysis"),
        translate("Subdiv_AnalyseScheme", "Eigen-analysis of the local subdivision matrix of:"),
        choices, 0, False)
    return item if ok else None


def report_folder():
    return os.path.join(FreeCAD.getUserAppDataDir(), "SubdivWorkbench", "analysis")


def show_images(paths):
    """Open PNG files in FreeCAD's image viewer where it exists."""
    try:
        import ImageGui
    except ImportError:
        FreeCAD.Console.PrintLog("SubdivWorkbench: no ImageGui, plots not shown\n")
        return
    for path in paths:
        ImageGui.open(path)


class _Command:
    icon = "SubdivCurve.svg"
    menu = ""
    tip = ""

    def GetResources(self):
        return {"Pixmap": icon_path(self.icon), "MenuText": self.menu, "ToolTip": self.tip}


class CurveFromSelection(_Command):
    menu = QT_TRANSLATE_NOOP("Subdiv_CurveFromSelection", "Subdivision curve")
    tip = QT_TRANSLATE_NOOP("Subdiv_CurveFromSelection",
                            "Make a subdivision curve (exact limit B-spline) on each selected "
                            "Draft wire, sketch polygon or other shape with one wire")

    def IsActive(self):
        return any(has_one_wire(o) for o in FreeCADGui.Selection.getSelection())

    def Activated(self):
        doc = FreeCAD.ActiveDocument
        sources = [o for o in FreeCADGui.Selection.getSelection() if has_one_wire(o)]

        def make():
            return [make_subdiv_curve(source=s, doc=doc) for s in sources]
        made = transaction(doc, translate("Subdiv_CurveFromSelection", "Subdivision curve"), make)
        FreeCADGui.Selection.clearSelection()
        for obj in made:
            FreeCADGui.Selection.addSelection(obj)


class AnalyseScheme(_Command):
    icon = "SubdivAnalysis.svg"
    menu = QT_TRANSLATE_NOOP("Subdiv_AnalyseScheme", "Scheme analysis")
    tip = QT_TRANSLATE_NOOP("Subdiv_AnalyseScheme",
                            "Eigenvalues of the local subdivision matrix for valences 3-12, the "
                            "C1 conditions and the characteristic maps (thesis 2.3)")

    def IsActive(self):
        return True

    def Activated(self):
        from ..core import analysis, available_schemes
        choices = [s for s in available_schemes() if s in analysis.KINDS] + [CURVES]
        scheme = ask_scheme(choices)
        if not scheme:
            return None
        from ..app import progress
        from ..core import Cancelled
        folder = report_folder()
        try:
            if scheme == CURVES:
                result = analysis.curve_report(folder)
            else:
                with progress.task(translate("Subdiv_AnalyseScheme", "Scheme analysis") +
                                   f": {scheme}", 1) as step:
                    result = analysis.report(scheme, folder, progress=step)
        except Cancelled:
            FreeCAD.Console.PrintMessage(translate("SubdivWorkbench", "Cancelled") +
                                         f": {scheme}\n")
            return None
        FreeCAD.Console.PrintMessage(result["text"] + "\n" + "wrote " +
                                     ", ".join(result["files"]) + "\n")
        show_images([p for p in result["files"] if p.endswith(".png")])
        return result


_COMMANDS = {
    "Subdiv_CurveFromSelection": CurveFromSelection(),
    "Subdiv_AnalyseScheme": AnalyseScheme(),
}

for _name, _cmd in _COMMANDS.items():
    FreeCADGui.addCommand(_name, _cmd)

COMMANDS = list(_COMMANDS)
