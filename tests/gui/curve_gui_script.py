"""Runs inside a real FreeCAD window (``freecad curve_gui_script.py`` under xvfb-run): the curve
and analysis commands. Writes ``{check: [ok, detail]}`` to ``$SUBDIV_GUI_RESULT`` and quits."""

import json
import os
import tempfile
import traceback

import FreeCAD
import FreeCADGui
from PySide import QtGui

RESULT = os.environ["SUBDIV_GUI_RESULT"]
results = {}


def check(name):
    def wrap(fn):
        try:
            detail = fn()
            results[name] = [True, detail if detail is not None else ""]
        except Exception:
            results[name] = [False, traceback.format_exc()]
        return fn
    return wrap


try:
    FreeCADGui.activateWorkbench("SubdivWorkbenchGui")
    QtGui.QApplication.processEvents()
    from SubdivWorkbench.gui import curve_commands

    @check("curve commands registered with icons")
    def _():
        have = FreeCADGui.listCommands()
        assert all(c in have for c in curve_commands.COMMANDS), curve_commands.COMMANDS
        for c in curve_commands._COMMANDS.values():
            assert os.path.isfile(c.GetResources()["Pixmap"]), c.GetResources()
        return curve_commands.COMMANDS

    @check("Subdiv_CurveFromSelection, one undo step")
    def _():
        import Draft
        doc = FreeCAD.newDocument("CurveGui")
        doc.UndoMode = 1
        wire = Draft.make_wire([FreeCAD.Vector(*p) for p in
                                [(0, 0, 0), (4, 1, 0), (6, 4, 0), (2, 7, 0)]], closed=True)
        doc.recompute()
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(wire)
        undo = doc.UndoCount
        FreeCADGui.runCommand("Subdiv_CurveFromSelection", 0)
        QtGui.QApplication.processEvents()
        made = [o for o in doc.Objects if o.Name.startswith("SubdivCurve")]
        assert len(made) == 1 and made[0].isValid(), [o.Name for o in doc.Objects]
        assert made[0].Shape.isClosed() and made[0].Source == wire
        assert doc.UndoCount == undo + 1
        doc.undo()
        assert not [o for o in doc.Objects if o.Name.startswith("SubdivCurve")]
        return made[0].Status

    @check("Subdiv_AnalyseScheme writes the report")
    def _():
        folder = tempfile.mkdtemp(prefix="subdiv-analysis-")
        curve_commands.ask_scheme = lambda choices: "catmull-clark"
        curve_commands.report_folder = lambda: folder
        result = curve_commands._COMMANDS["Subdiv_AnalyseScheme"].Activated()
        QtGui.QApplication.processEvents()
        assert all(r["ok"] for r in result["rows"]), result["text"]
        pngs = [p for p in result["files"] if p.endswith(".png")]
        assert len(pngs) == 2 and all(os.path.getsize(p) > 1000 for p in pngs)
        return sorted(os.listdir(folder))
except Exception:
    results["script"] = [False, traceback.format_exc()]
finally:
    with open(RESULT, "w") as f:
        json.dump(results, f, indent=1)
    QtGui.QApplication.instance().quit()
