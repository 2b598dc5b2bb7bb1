"""Runs inside a real FreeCAD window (``freecad mesh_gui_script.py`` under xvfb-run): *Mesh by
deviation* is registered and active only on B-rep shapes (running it on a selection needs a real
click in the 3D view, which this script does not do yet: under Xvfb the view stayed blank; the
command's work is tested headless in tests/app/test_brep_tolerance.py). Writes ``{check: [ok,
detail]}`` to ``$SUBDIV_GUI_RESULT`` and quits."""

import json
import os
import traceback

import FreeCAD
import FreeCADGui
from PySide import QtGui

RESULT = os.environ["SUBDIV_GUI_RESULT"]
SHOTS = os.environ.get("SUBDIV_GUI_SHOTS")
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


def process():
    for _ in range(5):
        QtGui.QApplication.processEvents()


try:
    FreeCADGui.activateWorkbench("SubdivWorkbenchGui")
    process()
    import SubdivWorkbench as sw
    from SubdivWorkbench.gui import mesh_commands

    @check("Subdiv_MeshByDeviation registered with an icon")
    def _():
        assert "Subdiv_MeshByDeviation" in FreeCADGui.listCommands()
        assert os.path.isfile(mesh_commands.MeshByDeviation().GetResources()["Pixmap"])

    doc = FreeCAD.newDocument("MeshGui")
    pts = [(0, 0, 0), (4, 0, 0), (4, 4, 0), (0, 4, 0), (0, 0, 4), (4, 0, 4), (4, 4, 4), (0, 4, 4)]
    faces = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
    shp = sw.make_subdiv_shape(points=pts, faces=faces, doc=doc)

    @check("Subdiv_MeshByDeviation inactive without a B-rep selected")
    def _():
        FreeCADGui.Selection.clearSelection()
        assert not mesh_commands.MeshByDeviation().IsActive()
        assert mesh_commands._meshable(shp)
        assert not mesh_commands._meshable(doc.addObject("App::FeaturePython", "Plain"))
except Exception:
    results["script"] = [False, traceback.format_exc()]
finally:
    with open(RESULT, "w") as f:
        json.dump(results, f, indent=1)
    QtGui.QApplication.instance().quit()
