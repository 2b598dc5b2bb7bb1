"""Commands that bring a cage in and out of the stored form: import a cage file, export the cage,
detach a surface from its Source (registered on import; ``COMMANDS`` lists them in toolbar order).

Each calls the macro API (:mod:`SubdivWorkbench.app.cage_edit`), which makes the undo step; a file
that cannot be read or a refused edit is reported in the report view and changes nothing.
"""

import os

import FreeCAD
import FreeCADGui

from ..app import cage_edit, failure
from ..app.compat import QT_TRANSLATE_NOOP, translate
from ..app.surface import is_subdiv_surface
from ..core import CageError
from . import icon_path
from .panels import transaction

FILTER = ("Cage files (*.obj *.off *.ply);;OBJ with OpenSubdiv tags (*.obj);;OFF (*.off);;"
          "PLY (*.ply)")


def ask_import_path():
    """The cage file to open (an open dialog; tests replace this function)."""
    from PySide import QtGui
    path, _ = QtGui.QFileDialog.getOpenFileName(
        FreeCADGui.getMainWindow(), translate("Subdiv_ImportCage", "Import cage"), "", FILTER)
    return path or None


def ask_export_path(obj):
    """The file to write ``obj``'s cage to (a save dialog; tests replace this function)."""
    from PySide import QtGui
    path, _ = QtGui.QFileDialog.getSaveFileName(
        FreeCADGui.getMainWindow(), translate("Subdiv_ExportCage", "Export cage"),
        f"{obj.Label}.obj", FILTER)
    return path or None


def _surfaces():
    return [o for o in FreeCADGui.Selection.getSelection() if is_subdiv_surface(o)]


def _report(what, exc):
    failure.refused(what, exc)               # one line (app/failure.py)


class _Command:
    icon = menu = tip = ""

    def GetResources(self):
        return {"Pixmap": icon_path(self.icon), "MenuText": self.menu, "ToolTip": self.tip}


class ImportCage(_Command):
    icon = "ImportCage.svg"
    menu = QT_TRANSLATE_NOOP("Subdiv_ImportCage", "Import cage...")
    tip = QT_TRANSLATE_NOOP("Subdiv_ImportCage", "Open an OBJ (OpenSubdiv crease, corner, hole "
                            "and knot tags kept), OFF or PLY cage as a subdivision surface with "
                            "an editable stored cage")

    def IsActive(self):
        return True

    def Activated(self):
        path = ask_import_path()
        if not path:
            return None
        doc = FreeCAD.ActiveDocument or FreeCAD.newDocument()
        try:
            surf = cage_edit.import_cage(path, doc)
        except CageError as exc:
            _report(translate("Subdiv_ImportCage", "Import cage"), exc)
            return None
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(surf)
        view = getattr(FreeCADGui.ActiveDocument, "ActiveView", None)
        if view is not None and hasattr(view, "fitAll"):
            view.fitAll()
        FreeCAD.Console.PrintMessage(f"SubdivWorkbench: imported {path} as {surf.Label}\n")
        return surf


class ExportCage(_Command):
    icon = "ExportCage.svg"
    menu = QT_TRANSLATE_NOOP("Subdiv_ExportCage", "Export cage...")
    tip = QT_TRANSLATE_NOOP("Subdiv_ExportCage", "Write the selected surface's control cage as "
                            "OBJ (with its creases, corners, holes and knots as tags), OFF or PLY")

    def IsActive(self):
        return len(_surfaces()) == 1

    def Activated(self):
        obj = _surfaces()[0]
        path = ask_export_path(obj)
        if not path:
            return None
        if not os.path.splitext(path)[1]:
            path += ".obj"
        try:
            cage_edit.export_cage(obj, path)
        except CageError as exc:
            _report(translate("Subdiv_ExportCage", "Export cage"), exc)
            return None
        FreeCAD.Console.PrintMessage(f"SubdivWorkbench: wrote {path}\n")
        return path


class DetachSource(_Command):
    icon = "DetachSource.svg"
    menu = QT_TRANSLATE_NOOP("Subdiv_DetachSource", "Detach cage from source")
    tip = QT_TRANSLATE_NOOP("Subdiv_DetachSource", "Copy the cage of each selected surface's "
                            "Source into the surface and remove the link, so the cage can be "
                            "edited (the surface stays the same)")

    def IsActive(self):
        return any(o.Source is not None for o in _surfaces())

    def Activated(self):
        surfaces = [o for o in _surfaces() if o.Source is not None]
        doc = surfaces[0].Document
        try:
            transaction(doc, translate("Subdiv_DetachSource", "Detach cage from source"),
                        lambda: [cage_edit.detach_source(o) for o in surfaces])
        except CageError:
            return None                      # reported by transaction()
        return surfaces


_COMMANDS = {"Subdiv_ImportCage": ImportCage(), "Subdiv_ExportCage": ExportCage(),
             "Subdiv_DetachSource": DetachSource()}
for _name, _cmd in _COMMANDS.items():
    FreeCADGui.addCommand(_name, _cmd)

COMMANDS = list(_COMMANDS)
