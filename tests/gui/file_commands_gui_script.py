"""Runs inside a real FreeCAD window (``freecad file_commands_gui_script.py`` under xvfb-run):
the Import cage / Export cage / Detach cage from source commands (gui/cage_file_commands.py).

Writes ``{check: [ok, detail]}`` as JSON to ``$SUBDIV_GUI_RESULT`` and quits. The file dialogs are
replaced by functions returning the path (as the other GUI tests do); ``$SUBDIV_GUI_SHOTS``
(optional): a folder for screenshots.
"""

import json
import os
import tempfile
import traceback

import FreeCAD
import FreeCADGui
from PySide import QtGui

RESULT = os.environ["SUBDIV_GUI_RESULT"]
SHOTS = os.environ.get("SUBDIV_GUI_SHOTS")
results = {}

OBJ = """v 0 0 0
v 10 0 0
v 10 10 0
v 0 10 0
v 0 0 10
v 10 0 10
v 10 10 10
v 0 10 10
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
t crease 2/1/0 4 5 10
t corner 1/1/0 6 3
"""


def check(name):
    def wrap(fn):
        try:
            detail = fn()
            results[name] = [True, detail if detail is not None else ""]
        except Exception:
            results[name] = [False, traceback.format_exc()]
        return fn
    return wrap


def process():
    QtGui.QApplication.processEvents()


def shot(name):
    if not SHOTS:
        return None
    FreeCADGui.ActiveDocument.ActiveView.viewIsometric()
    FreeCADGui.SendMsgToActiveView("ViewFit")
    process()
    path = os.path.join(SHOTS, name)
    FreeCADGui.ActiveDocument.ActiveView.saveImage(path, 640, 480, "White")
    assert os.path.getsize(path) > 1000
    return path


try:
    FreeCADGui.activateWorkbench("SubdivWorkbenchGui")
    process()
    from SubdivWorkbench.gui import cage_file_commands as cfc
    tmp = tempfile.mkdtemp(prefix="subdiv-file-cmds-")
    state = {}

    @check("commands registered with icons, in the workbench")
    def _():
        have = FreeCADGui.listCommands()
        for name, cmd in cfc._COMMANDS.items():
            assert name in have, name
            assert os.path.isfile(cmd.GetResources()["Pixmap"]), cmd.GetResources()
        bars = [t.windowTitle() for t in FreeCADGui.getMainWindow().findChildren(QtGui.QToolBar)]
        assert any("cage file" in b for b in bars), bars
        return cfc.COMMANDS

    @check("Import cage: a surface with the file's polygons and tags, one undo step")
    def _():
        path = os.path.join(tmp, "tagged.obj")
        with open(path, "w") as f:
            f.write(OBJ)
        doc = FreeCAD.newDocument("FileCommands")
        doc.UndoMode = 1
        cfc.ask_import_path = lambda: path
        undo = doc.UndoCount
        FreeCADGui.runCommand("Subdiv_ImportCage", 0)
        process()
        surfs = [o for o in doc.Objects if o.Label == "tagged"]
        assert len(surfs) == 1, [o.Label for o in doc.Objects]
        surf = surfs[0]
        assert surf.isValid(), surf.Status
        assert list(surf.CageFaceSizes) == [4] * 6
        assert dict(surf.Sharpness) == {"4-5": "10.0"}, dict(surf.Sharpness)
        assert dict(surf.CornerSharpness) == {"6": "3.0"}, dict(surf.CornerSharpness)
        assert doc.UndoCount == undo + 1, (doc.UndoCount, undo)
        assert surf.ViewObject is not None and surf.ViewObject.Visibility
        state["doc"], state["surf"] = doc, surf
        return shot("import_cage.png")

    @check("Export cage writes the tags back")
    def _():
        from SubdivWorkbench.core import io
        surf = state["surf"]
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(surf)
        out = os.path.join(tmp, "back.obj")
        cfc.ask_export_path = lambda obj: out
        assert FreeCADGui.Command.get("Subdiv_ExportCage").isActive() if hasattr(
            FreeCADGui, "Command") else True
        FreeCADGui.runCommand("Subdiv_ExportCage", 0)
        back = io.read(out)
        assert back.n_faces == 6 and back.corner_sharpness == {6: 3.0}, back.corner_sharpness
        assert {frozenset(k) for k in back.sharpness} == {frozenset((4, 5))}
        return out

    @check("Detach cage from source: link removed, surface unchanged, one undo step")
    def _():
        doc = state["doc"]
        import SubdivWorkbench as sw
        box = doc.addObject("Part::Box", "Box")
        surf = sw.make_subdiv_surface(source=box, levels=2, doc=doc)
        doc.recompute()
        before = [(p.x, p.y, p.z) for p in surf.Mesh.Points]
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(surf)
        undo = doc.UndoCount
        FreeCADGui.runCommand("Subdiv_DetachSource", 0)
        process()
        assert surf.Source is None
        assert [(p.x, p.y, p.z) for p in surf.Mesh.Points] == before
        assert doc.UndoCount == undo + 1, (doc.UndoCount, undo)
        doc.undo()
        doc.recompute()
        assert surf.Source == box
        return len(before)
except Exception:
    results["script"] = [False, traceback.format_exc()]
finally:
    with open(RESULT, "w") as f:
        json.dump(results, f, indent=1)
    QtGui.QApplication.instance().quit()
