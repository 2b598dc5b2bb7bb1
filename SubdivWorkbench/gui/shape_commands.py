"""Commands of the CAD bridge: B-rep shape from the selected subdivision surface; STEP/IGES/BREP
export (registered on import; ``COMMANDS`` lists them in toolbar order)."""

import FreeCAD
import FreeCADGui

from ..app import failure, preferences, shape_api
from ..app.compat import QT_TRANSLATE_NOOP, translate
from ..app.shape import is_subdiv_shape
from ..app.surface import is_subdiv_surface
from . import icon_path
from .commands import cancellable_step, save_dialog


def ask_export_path(obj):
    """The file to export ``obj`` to (a save dialog; tests replace this function)."""
    return save_dialog(translate("Subdiv_ExportShape", "Export B-rep"), f"{obj.Label}.step",
                       "STEP (*.step *.stp);;IGES (*.iges *.igs);;BREP (*.brep *.brp)")


class ToShape:
    def GetResources(self):
        return {"Pixmap": icon_path("ToShape.svg"),
                "MenuText": QT_TRANSLATE_NOOP("Subdiv_ToShape", "Convert to B-rep solid"),
                "ToolTip": QT_TRANSLATE_NOOP("Subdiv_ToShape", "Make a B-spline shape (a solid "
                                             "for closed cages) that follows each selected "
                                             "subdivision surface")}

    def IsActive(self):
        return any(is_subdiv_surface(o) for o in FreeCADGui.Selection.getSelection())

    def Activated(self):
        surfaces = [o for o in FreeCADGui.Selection.getSelection() if is_subdiv_surface(o)]
        doc = surfaces[0].Document
        depth = preferences.get("BrepDepth")
        made, _ = cancellable_step(
            doc, translate("Subdiv_ToShape", "Convert to B-rep"),
            lambda: [shape_api.make_subdiv_shape(surface=s, doc=doc, depth=depth)
                     for s in surfaces])
        return made


class ExportShape:
    def GetResources(self):
        return {"Pixmap": icon_path("ExportBrep.svg"),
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
            try:
                shape_api.export_shape(obj, path)
            except (ValueError, OSError) as exc:     # a missing folder, a bad extension
                failure.refused(translate("Subdiv_ExportShape", "not written"), exc)
                return
            FreeCAD.Console.PrintMessage(f"SubdivWorkbench: wrote {path}\n")


_COMMANDS = {"Subdiv_ToShape": ToShape(), "Subdiv_ExportShape": ExportShape()}
for _name, _cmd in _COMMANDS.items():
    FreeCADGui.addCommand(_name, _cmd)

COMMANDS = list(_COMMANDS)
