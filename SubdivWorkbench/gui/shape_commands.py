"""Commands of the CAD bridge: B-rep shape from the selected subdivision surface; STEP/IGES/BREP
export (registered on import; ``COMMANDS`` lists them in toolbar order)."""

import FreeCAD
import FreeCADGui

from ..app import shape_api
from ..app.compat import QT_TRANSLATE_NOOP, translate
from ..app.shape import is_subdiv_shape
from ..app.surface import is_subdiv_surface
from . import icon_path
from .panels import transaction


def ask_export_path(obj):
    """The file to export ``obj`` to (a save dialog; tests replace this function)."""
    from PySide import QtGui
    path, _ = QtGui.QFileDialog.getSaveFileName(
        FreeCADGui.getMainWindow(), translate("Subdiv_ExportShape", "Export B-rep"),
        f"{obj.Label}.step", "STEP (*.step *.stp);;IGES (*.iges *.igs);;BREP (*.brep *.brp)")
    return path or None


class ToShape:
    def GetResources(self):
        return {"Pixmap": icon_path("SubdivSurface.svg"),
                "MenuText": QT_TRANSLATE_NOOP("Subdiv_ToShape", "Convert to B-rep solid"),
                "ToolTip": QT_TRANSLATE_NOOP("Subdiv_ToShape", "Make a B-spline shape (a solid "
                                             "for closed cages) that follows each selected "
                                             "subdivision surface")}

    def IsActive(self):
        return any(is_subdiv_surface(o) for o in FreeCADGui.Selection.getSelection())

    def Activated(self):
        surfaces = [o for o in FreeCADGui.Selection.getSelection() if is_subdiv_surface(o)]
        doc = surfaces[0].Document
        transaction(doc, translate("Subdiv_ToShape", "Convert to B-rep"),
                    lambda: [shape_api.make_subdiv_shape(surface=s, doc=doc) for s in surfaces])


class ExportShape:
    def GetResources(self):
        return {"Pixmap": icon_path("Export.svg"),
                "MenuText": QT_TRANSLATE_NOOP("Subdiv_ExportShape", "Export B-rep..."),
                "ToolTip": QT_TRANSLATE_NOOP("Subdiv_ExportShape", "Write the selected B-rep "
                                             "shape as STEP, IGES or BREP")}

    def IsActive(self):
        sel = FreeCADGui.Selection.getSelection()
        return len(sel) == 1 and (is_subdiv_shape(sel[0]) or hasattr(sel[0], "Shape"))

    def Activated(self):
        obj = FreeCADGui.Selection.getSelection()[0]
        path = ask_export_path(obj)
        if path:
            from ..core import CageError
            try:
                shape_api.export_shape(obj, path)
            except (CageError, ValueError) as exc:        # a missing folder, a bad extension
                FreeCAD.Console.PrintError(f"SubdivWorkbench: not written: {exc}\n")
                return
            FreeCAD.Console.PrintMessage(f"SubdivWorkbench: wrote {path}\n")


_COMMANDS = {"Subdiv_ToShape": ToShape(), "Subdiv_ExportShape": ExportShape()}
for _name, _cmd in _COMMANDS.items():
    FreeCADGui.addCommand(_name, _cmd)

COMMANDS = list(_COMMANDS)
