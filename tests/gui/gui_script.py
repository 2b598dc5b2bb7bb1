"""Runs inside a real FreeCAD window (``freecad gui_script.py`` under xvfb-run).

Writes ``{check: [ok, detail]}`` as JSON to ``$SUBDIV_GUI_RESULT`` and quits; the exit code of
FreeCAD says nothing, the result file does. ``$SUBDIV_GUI_SHOTS`` (optional): a folder for
screenshots.
"""

import json
import math
import os
import tempfile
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
    QtGui.QApplication.processEvents()


try:
    @check("workbench activates")
    def _():
        FreeCADGui.activateWorkbench("SubdivWorkbenchGui")
        process()
        wb = FreeCADGui.activeWorkbench()
        assert type(wb).__name__ == "SubdivWorkbenchGui", type(wb).__name__
        return FreeCAD.Version()[:3]

    from SubdivWorkbench.gui import commands, panels, view_surface

    @check("commands registered with icons")
    def _():
        have = FreeCADGui.listCommands()
        missing = [c for c in commands.COMMANDS if c not in have]
        assert not missing, missing
        for c in commands.COMMANDS:
            icon = FreeCADGui.Command.get(c).getInfo()["pixmap"] if hasattr(
                FreeCADGui, "Command") else commands._COMMANDS[c].GetResources()["Pixmap"]
            assert icon, c
        for c in commands._COMMANDS.values():
            assert os.path.isfile(c.GetResources()["Pixmap"]), c.GetResources()
        return len(commands.COMMANDS)

    doc = FreeCAD.newDocument("GuiFixture")
    doc.UndoMode = 1
    box = doc.addObject("Part::Box", "Box")
    doc.recompute()
    state = {}

    def run(name):
        FreeCADGui.runCommand(name, 0)
        process()

    @check("Subdiv_SurfaceFromSelection")
    def _():
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(box)
        before = doc.UndoCount
        run("Subdiv_SurfaceFromSelection")
        surf = [o for o in doc.Objects if o.TypeId == "Mesh::FeaturePython"][-1]
        assert surf.Source == box and surf.isValid(), surf.Status
        assert type(surf.ViewObject.Proxy).__name__ == "ViewProviderSubdivSurface"
        assert box.ViewObject.Visibility is False
        assert doc.UndoCount == before + 1, (before, doc.UndoCount)
        state["surf"] = surf
        return surf.Status

    for kind, values, _counts in (("Cube", {"divisions": 2}, (98 + 0, None)),
                                 ("Cylinder", {"sides": 5, "segments": 2}, None),
                                 ("Torus", {"sides": 5, "rings": 3}, None),
                                 ("Plane", {"nx": 3, "ny": 2}, None)):
        @check(f"Subdiv_Cage{kind}")
        def _(kind=kind, values=values):
            n = len(doc.Objects)
            run(f"Subdiv_Cage{kind}")
            panel = panels.ACTIVE
            assert isinstance(panel, panels.PrimitivePanel), panel
            panel.set_values(levels=1, **values)
            panel.accept()
            process()
            obj = panel.created
            assert len(doc.Objects) == n + 1 and obj.isValid(), obj.Status
            from SubdivWorkbench.app import primitives
            pts, faces = primitives.make(kind.lower(), **values)
            assert len(obj.CagePoints) == len(pts) and len(obj.CageFaceSizes) == len(faces)
            return obj.Status

    surf = state["surf"]

    def select(obj):
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(obj)

    @check("Subdiv_LevelUp / LevelDown, one undo step each")
    def _():
        select(surf)
        level, facets = surf.Levels, surf.Mesh.CountFacets
        before = doc.UndoCount
        run("Subdiv_LevelUp")
        assert surf.Levels == level + 1 and surf.Mesh.CountFacets == 4 * facets
        assert doc.UndoCount == before + 1
        doc.undo()
        doc.recompute()
        assert surf.Levels == level and surf.Mesh.CountFacets == facets
        run("Subdiv_LevelDown")
        assert surf.Levels == level - 1
        doc.undo()
        doc.recompute()
        return surf.Levels

    @check("Subdiv_ToggleCage")
    def _():
        select(surf)
        shown = surf.ViewObject.ShowCage
        run("Subdiv_ToggleCage")
        assert surf.ViewObject.ShowCage is (not shown)
        assert surf.ViewObject.Proxy.switch.whichChild.getValue() == (0 if not shown else -1)
        run("Subdiv_ToggleCage")
        assert surf.ViewObject.ShowCage is shown

    @check("Subdiv_ToMesh")
    def _():
        select(surf)
        run("Subdiv_ToMesh")
        mesh = doc.Objects[-1]
        assert mesh.TypeId == "Mesh::Feature", mesh.TypeId
        assert mesh.Mesh.CountFacets == surf.Mesh.CountFacets

    @check("Subdiv_Export")
    def _():
        select(surf)
        path = os.path.join(tempfile.mkdtemp(), "surf.stl")
        commands.ask_export_path = lambda obj: path
        run("Subdiv_Export")
        size = os.path.getsize(path)
        assert size == 84 + 50 * surf.Mesh.CountFacets, size      # binary STL
        return size

    @check("Subdiv_EditEdges panel changes sharpness and spacing")
    def _():
        select(surf)
        run("Subdiv_EditEdges")
        panel = panels.ACTIVE
        assert isinstance(panel, panels.EdgePanel), panel
        assert panel.list.count() == 12
        edges = view_surface.stored_edges(surf)
        corner = [k for k, e in enumerate(edges.tolist()) if 0 in e]
        # rows picked in the panel's edge list become Edge<k> (from 1) in FreeCAD's selection
        # (clicks in the 3D view: tests/gui/cage_edit_gui_script.py)
        FreeCADGui.Selection.clearSelection()
        for k in corner:
            panel.list.item(k).setSelected(True)
        process()
        assert panel.selected_rows() == corner, panel.selected_rows()
        names = [n for s in FreeCADGui.Selection.getSelectionEx() for n in s.SubElementNames]
        assert sorted(names) == sorted(f"Edge{k + 1}" for k in corner), names
        assert surf.ViewObject.Proxy.editor.overlay.selected["Edge"] == set(corner)
        before_pts = [(p.x, p.y, p.z) for p in surf.Mesh.Points]
        undo = doc.UndoCount
        panel.infinite.setChecked(True)
        assert panel.apply_sharpness()
        process()
        assert surf.isValid(), surf.Status
        after_pts = [(p.x, p.y, p.z) for p in surf.Mesh.Points]
        moved = max(math.dist(a, b) for a, b in zip(before_pts, after_pts))
        assert moved > 0.1, moved
        assert doc.UndoCount == undo + 1
        assert set(surf.Sharpness.values()) == {"inf"}
        kinds = view_surface.edge_kinds(surf, edges)
        assert [kinds[k] for k in corner] == ["crease"] * 3
        panel.spacing.setValue(0.5)
        assert panel.apply_spacing()
        assert surf.KnotSpacings[f"{edges[corner[0]][0]}-{edges[corner[0]][1]}"] == "0.5"
        assert doc.UndoCount == undo + 2
        doc.undo()
        doc.undo()
        doc.recompute()
        assert dict(surf.Sharpness) == {} and dict(surf.KnotSpacings) == {}
        back = [(p.x, p.y, p.z) for p in surf.Mesh.Points]
        assert max(math.dist(a, b) for a, b in zip(before_pts, back)) < 1e-6
        panel.accept()
        process()
        assert panels.ACTIVE is None and FreeCADGui.Control.activeDialog() is False
        return moved

    @check("screenshot")
    def _():
        if not SHOTS:
            return "no folder"
        FreeCADGui.ActiveDocument.ActiveView.viewIsometric()
        FreeCADGui.SendMsgToActiveView("ViewFit")
        process()
        path = os.path.join(SHOTS, "gui_fixture.png")
        FreeCADGui.ActiveDocument.ActiveView.saveImage(path, 640, 480, "White")
        assert os.path.getsize(path) > 1000
        return path
except Exception:
    results["script"] = [False, traceback.format_exc()]
finally:
    with open(RESULT, "w") as f:
        json.dump(results, f, indent=1)
    QtGui.QApplication.instance().quit()
