"""The workbench's commands (registered on import; ``COMMANDS`` lists them in toolbar order).

Each command builds a call to the macro API (:mod:`SubdivWorkbench.app.api`) inside one
transaction, so every action is one undo step. Menu texts and tooltips are marked with
``QT_TRANSLATE_NOOP`` in the command's own context, as FreeCAD translates them.
"""

import os

import FreeCAD
import FreeCADGui

from ..app import api, failure, preferences, progress
from ..app.compat import QT_TRANSLATE_NOOP, open_transaction, translate
from ..app.surface import is_subdiv_surface, max_levels
from ..core import CageError
from . import icon_path
from .panels import PrimitivePanel

#: where FreeCAD keeps the folder of its last file dialog (its own import/export use it)
FILE_DIALOG_PARAM = ("User parameter:BaseApp/Preferences/General", "FileOpenSavePath")


def selected_surfaces():
    return [o for o in FreeCADGui.Selection.getSelection() if is_subdiv_surface(o)]


def last_folder():
    """FreeCAD's last-used file dialog folder (the home folder when there is none)."""
    path = FreeCAD.ParamGet(FILE_DIALOG_PARAM[0]).GetString(FILE_DIALOG_PARAM[1], "")
    return path if path and os.path.isdir(path) else os.path.expanduser("~")


def remember_folder(path):
    if path:
        FreeCAD.ParamGet(FILE_DIALOG_PARAM[0]).SetString(FILE_DIALOG_PARAM[1],
                                                         os.path.dirname(os.path.abspath(path)))


def save_dialog(title, name, filters):
    """A save dialog opening in FreeCAD's last-used folder; the chosen folder becomes it."""
    from PySide import QtGui
    path, _ = QtGui.QFileDialog.getSaveFileName(
        FreeCADGui.getMainWindow(), title, os.path.join(last_folder(), name), filters)
    remember_folder(path)
    return path or None


def ask_export_path(obj):
    """The file to export ``obj`` to (a save dialog; tests replace this function)."""
    return save_dialog(translate("Subdiv_Export", "Export subdivision mesh"), f"{obj.Label}.stl",
                       "STL (*.stl);;OBJ (*.obj);;PLY (*.ply)")


def cancellable_step(doc, name, fn):
    """``fn()`` as one undo step, taken back when the user cancels the long work inside (a cancel
    inside ``execute`` never reaches the caller of ``recompute``: the progress module counts it):
    new objects go, changed properties come back, the features keep their previous results.
    Returns ``(result, cancelled)``; a refusal (``CageError``) is reported in one line and gives
    ``(None, False)``, another error is reported and raised."""
    before = progress.cancel_count()
    own = open_transaction(doc, name)       # none on a document without undo
    try:
        result = fn()
    except CageError as exc:            # a refusal (checked before anything was added)
        if own:
            doc.abortTransaction()
        failure.refused(name, exc)
        return None, False
    except Exception as exc:
        if own:
            doc.abortTransaction()
        failure.refused(name, exc)
        raise
    if progress.cancel_count() == before:
        if own:
            doc.commitTransaction()
        return result, False
    if own:
        doc.abortTransaction()
    doc.recompute()             # the kept plans make this a quick re-apply
    FreeCAD.Console.PrintMessage(translate("SubdivWorkbench", "Cancelled") + f": {name}\n")
    return None, True


class _Command:
    icon = "Workbench.svg"
    menu = ""
    tip = ""

    def GetResources(self):
        return {"Pixmap": icon_path(self.icon), "MenuText": self.menu, "ToolTip": self.tip}

    def IsActive(self):
        return FreeCAD.ActiveDocument is not None


class SurfaceFromSelection(_Command):
    icon = "SubdivSurface.svg"
    menu = QT_TRANSLATE_NOOP("Subdiv_SurfaceFromSelection", "Subdivision surface")
    tip = QT_TRANSLATE_NOOP("Subdiv_SurfaceFromSelection",
                            "Make a subdivision surface on each selected object (a Part shape "
                            "with planar polygon faces, a Mesh or another subdivision surface)")

    def IsActive(self):
        return bool(FreeCADGui.Selection.getSelection())

    def Activated(self):
        doc = FreeCAD.ActiveDocument
        sources = FreeCADGui.Selection.getSelection()

        def make():
            return [api.make_subdiv_surface(
                source=s, doc=doc, scheme=preferences.get("DefaultScheme"),
                levels=min(preferences.get("DefaultLevels"), max_levels()),
                boundary=preferences.get("DefaultBoundary")) for s in sources]
        made, _ = cancellable_step(doc, translate("Subdiv_SurfaceFromSelection",
                                                  "Subdivision surface"), make)
        FreeCADGui.Selection.clearSelection()
        for obj in made or []:
            FreeCADGui.Selection.addSelection(obj)


class CagePrimitive(_Command):
    def __init__(self, kind, menu, tip):
        self.kind = kind
        self.icon = f"Cage{kind.capitalize()}.svg"
        self.menu, self.tip = menu, tip

    def IsActive(self):
        return True

    def Activated(self):
        if FreeCAD.ActiveDocument is None:
            FreeCAD.newDocument()
        FreeCADGui.Control.showDialog(PrimitivePanel(self.kind))


class EditEdges(_Command):
    icon = "EditEdges.svg"
    # the internal name stays Subdiv_EditEdges (toolbars and macros saved with it keep working)
    menu = QT_TRANSLATE_NOOP("Subdiv_EditEdges", "Edit cage")
    tip = QT_TRANSLATE_NOOP("Subdiv_EditEdges", "Cage edit mode of the selected surface: pick, "
                            "move and reshape its cage vertices, edges and faces in the 3D view; "
                            "sharpness, knot spacing, corners and holes in the panel (also by "
                            "double-click)")

    def IsActive(self):
        return len(selected_surfaces()) == 1

    def Activated(self):
        FreeCADGui.ActiveDocument.setEdit(selected_surfaces()[0].Name, 0)


class _OnSelectedSurfaces(_Command):
    """A command on every selected surface, as one undo step named ``undo`` (in ``context``)."""
    context = undo = ""

    def IsActive(self):
        return bool(selected_surfaces())

    def Activated(self):
        surfaces = selected_surfaces()
        doc = surfaces[0].Document
        return cancellable_step(doc, translate(self.context, self.undo),
                                lambda: self.act(surfaces, doc))[0]

    def act(self, surfaces, doc):
        raise NotImplementedError


class ChangeLevel(_OnSelectedSurfaces):
    context, undo = "Subdiv_Level", QT_TRANSLATE_NOOP("Subdiv_Level", "Change subdivision level")

    def __init__(self, step, icon, menu, tip):
        self.step, self.icon, self.menu, self.tip = step, icon, menu, tip

    def act(self, surfaces, doc):
        for obj in surfaces:
            obj.Levels = max(0, min(obj.Levels + self.step, max_levels()))
        doc.recompute()


class ToggleCage(_OnSelectedSurfaces):
    icon = "ToggleCage.svg"
    menu = QT_TRANSLATE_NOOP("Subdiv_ToggleCage", "Toggle cage")
    tip = QT_TRANSLATE_NOOP("Subdiv_ToggleCage", "Show or hide the control cage of the "
                            "selected subdivision surfaces")
    context, undo = "Subdiv_ToggleCage", menu

    def act(self, surfaces, doc):
        for obj in surfaces:
            obj.ViewObject.ShowCage = not obj.ViewObject.ShowCage


class ToMesh(_OnSelectedSurfaces):
    icon = "ToMesh.svg"
    menu = QT_TRANSLATE_NOOP("Subdiv_ToMesh", "Convert to mesh")
    tip = QT_TRANSLATE_NOOP("Subdiv_ToMesh", "Copy the selected surfaces' limit meshes into "
                            "plain Mesh features")
    context, undo = "Subdiv_ToMesh", menu

    def act(self, surfaces, doc):
        return [api.to_mesh_feature(o) for o in surfaces]


class Export(_Command):
    icon = "ExportMesh.svg"
    menu = QT_TRANSLATE_NOOP("Subdiv_Export", "Export mesh...")
    tip = QT_TRANSLATE_NOOP("Subdiv_Export", "Write the selected surface's mesh as STL, OBJ or "
                            "PLY")

    def IsActive(self):
        return len(selected_surfaces()) == 1

    def Activated(self):
        obj = selected_surfaces()[0]
        path = ask_export_path(obj)
        if path:
            try:
                api.export_mesh(obj, path)
            except (ValueError, OSError) as exc:     # a missing folder, a bad extension
                failure.refused(translate("Subdiv_Export", "not written"), exc)
                return
            FreeCAD.Console.PrintMessage(f"SubdivWorkbench: wrote {path}\n")


_COMMANDS = {
    "Subdiv_SurfaceFromSelection": SurfaceFromSelection(),
    "Subdiv_CageCube": CagePrimitive(
        "cube", QT_TRANSLATE_NOOP("Subdiv_CageCube", "Cage cube"),
        QT_TRANSLATE_NOOP("Subdiv_CageCube", "A subdivision surface on a cube cage")),
    "Subdiv_CageCylinder": CagePrimitive(
        "cylinder", QT_TRANSLATE_NOOP("Subdiv_CageCylinder", "Cage cylinder"),
        QT_TRANSLATE_NOOP("Subdiv_CageCylinder", "A subdivision surface on a capped cylinder "
                          "cage with chosen sides and segments")),
    "Subdiv_CageTorus": CagePrimitive(
        "torus", QT_TRANSLATE_NOOP("Subdiv_CageTorus", "Cage torus"),
        QT_TRANSLATE_NOOP("Subdiv_CageTorus", "A subdivision surface on a torus cage with "
                          "chosen counts")),
    "Subdiv_CagePlane": CagePrimitive(
        "plane", QT_TRANSLATE_NOOP("Subdiv_CagePlane", "Cage plane grid"),
        QT_TRANSLATE_NOOP("Subdiv_CagePlane", "A subdivision surface on an open grid of quads")),
    "Subdiv_EditEdges": EditEdges(),
    "Subdiv_LevelUp": ChangeLevel(
        1, "LevelUp.svg", QT_TRANSLATE_NOOP("Subdiv_LevelUp", "Level up"),
        QT_TRANSLATE_NOOP("Subdiv_LevelUp", "One more subdivision level")),
    "Subdiv_LevelDown": ChangeLevel(
        -1, "LevelDown.svg", QT_TRANSLATE_NOOP("Subdiv_LevelDown", "Level down"),
        QT_TRANSLATE_NOOP("Subdiv_LevelDown", "One subdivision level less")),
    "Subdiv_ToggleCage": ToggleCage(),
    "Subdiv_ToMesh": ToMesh(),
    "Subdiv_Export": Export(),
}

for _name, _cmd in _COMMANDS.items():
    FreeCADGui.addCommand(_name, _cmd)

COMMANDS = list(_COMMANDS)
