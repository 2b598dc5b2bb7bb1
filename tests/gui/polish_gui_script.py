"""Runs inside a real FreeCAD window (``freecad polish_gui_script.py`` under xvfb-run): what a user
sees of issue 11's fixes (visibility, display modes, report-view text, widget geometry, menus,
dialogs). Writes ``{check: [ok, detail]}`` to ``$SUBDIV_GUI_RESULT``; screenshots go to
``$SUBDIV_GUI_SHOTS`` when set."""

import json
import os
import tempfile
import traceback

import FreeCAD
import FreeCADGui
from PySide import QtCore, QtGui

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


def process(n=3):
    for _ in range(n):
        QtGui.QApplication.processEvents()


def click(widget, pos=None):
    """A real left click (press and release events) at ``pos`` (default: the centre)."""
    pos = pos or widget.rect().center()
    for kind in (QtCore.QEvent.MouseButtonPress, QtCore.QEvent.MouseButtonRelease):
        event = QtGui.QMouseEvent(kind, QtCore.QPointF(pos), QtCore.Qt.LeftButton,
                                  QtCore.Qt.LeftButton, QtCore.Qt.NoModifier)
        QtGui.QApplication.sendEvent(widget, event)


def report_view():
    return FreeCADGui.getMainWindow().findChild(QtGui.QTextEdit, "Report view")


def report_text():
    process()
    return report_view().toPlainText()


#: FreeCAD 0.20.2's own note after any recompute that left an object in error (1.0 instead
#: prints "<Label>: <message>" for each such object, which is the line the workbench prints on
#: 0.20.2)
FREECAD_NOTE = "Recompute failed! Please check report view."


def report_lines():
    """The report view's lines without their time stamps and FreeCAD's note above."""
    import re
    lines = [re.sub(r"^\d\d:\d\d:\d\d(\.\d+)?\s+", "", ln) for ln in report_text().splitlines()]
    return [ln for ln in lines if ln.strip() and ln.strip() != FREECAD_NOTE]


def run(name):
    FreeCADGui.runCommand(name, 0)
    process()


def select(*objs):
    FreeCADGui.Selection.clearSelection()
    for o in objs:
        FreeCADGui.Selection.addSelection(o)


def shot(name, w=480, h=360):
    """Screenshot of the 3D view: (path or None, count of non-background pixels)."""
    view = FreeCADGui.ActiveDocument.ActiveView
    view.viewIsometric()
    view.fitAll()
    process()
    path = os.path.join(SHOTS or tempfile.mkdtemp(), f"{name}.png")
    view.saveImage(path, w, h, "White")
    img = QtGui.QImage(path)
    white = QtGui.QColor("white").rgb()
    drawn = sum(1 for y in range(0, img.height(), 4) for x in range(0, img.width(), 4)
                if img.pixel(x, y) != white)
    return path, drawn


def modal_later(fn, ms=400):
    """Run ``fn(modal widget)`` once a modal dialog is up (the command that opens it blocks)."""
    out = {}

    def go():
        widget = QtGui.QApplication.activeModalWidget()
        try:
            out["value"] = fn(widget)
        except Exception:
            out["error"] = traceback.format_exc()
            if widget is not None:
                widget.reject()
    QtCore.QTimer.singleShot(ms, go)
    return out


HEADLESS = """
import FreeCAD, Part
import SubdivWorkbench as sw
doc = FreeCAD.newDocument("Headless")
sw.make_subdiv_shape(points=[(0, 0, 0), (9, 0, 0), (9, 9, 0), (0, 9, 0)],
                     faces=[(0, 1, 2, 3)], doc=doc, solid=False)
wire = doc.addObject("Part::Feature", "Polygon")
wire.Shape = Part.makePolygon([FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(9, 0, 0),
                               FreeCAD.Vector(9, 9, 0)])
sw.make_subdiv_curve(source=wire, doc=doc)
sw.make_cage_primitive("cube", doc=doc, levels=1)
doc.saveAs({path!r})
"""

try:
    FreeCADGui.activateWorkbench("SubdivWorkbenchGui")
    process()
    from SubdivWorkbench.app import preferences as prefs
    from SubdivWorkbench.gui import commands, panels, progress_dialog, view_surface
    import Part

    doc = FreeCAD.newDocument("Polish")
    doc.UndoMode = 1
    box = doc.addObject("Part::Box", "Box")
    doc.recompute()
    state = {}

    @check("B-rep and curve results are visible, with icons; sources hidden and nested")
    def _():
        select(box)
        run("Subdiv_SurfaceFromSelection")
        surf = [o for o in doc.Objects if o.TypeId == "Mesh::FeaturePython"][-1]
        state["surf"] = surf
        select(surf)
        run("Subdiv_ToShape")
        shp = [o for o in doc.Objects if o.TypeId == "Part::FeaturePython"][-1]
        assert shp.isValid(), shp.Status
        vp = shp.ViewObject
        assert type(vp.Proxy).__name__ == "ViewProviderSubdivShape", vp.Proxy
        assert vp.DisplayMode == "Flat Lines", vp.DisplayMode
        assert vp.Visibility and not surf.ViewObject.Visibility
        assert vp.Proxy.getIcon().endswith("SubdivShape.svg")
        assert vp.Proxy.claimChildren() == [surf]
        for name in ("CagePoints", "Scheme", "KnotSpacings"):
            assert shp.getEditorMode(name) == ["Hidden"], (name, shp.getEditorMode(name))
        assert shp.getEditorMode("Depth") == []
        FreeCADGui.ActiveDocument.ActiveView.setCameraType("Orthographic")
        path, drawn = shot("brep_visible")
        assert drawn > 200, drawn          # the shape fills part of the view
        wire = doc.addObject("Part::Feature", "Polygon")
        wire.Shape = Part.makePolygon([FreeCAD.Vector(*p) for p in
                                       ((0, 0, 0), (20, 0, 0), (20, 20, 0), (0, 20, 5))])
        doc.recompute()
        select(wire)
        run("Subdiv_CurveFromSelection")
        curve = doc.Objects[-1]
        assert curve.isValid(), curve.Status
        cvp = curve.ViewObject
        assert type(cvp.Proxy).__name__ == "ViewProviderSubdivCurve", cvp.Proxy
        assert cvp.DisplayMode != "" and cvp.Visibility and not wire.ViewObject.Visibility
        assert cvp.Proxy.claimChildren() == [wire]
        assert cvp.Proxy.getIcon().endswith("SubdivCurve.svg")
        state["shape"], state["curve"] = shp, curve
        return [path, drawn, vp.DisplayMode, cvp.DisplayMode]

    @check("deleting a B-rep result shows its surface again")
    def _():
        import SubdivWorkbench as sw
        from SubdivWorkbench.app import primitives
        pts, faces = primitives.cube(4.0)
        surf = sw.make_subdiv_surface(points=pts, faces=faces, levels=1, doc=doc)
        shp = sw.make_subdiv_shape(surface=surf, doc=doc)
        assert not surf.ViewObject.Visibility and shp.ViewObject.Visibility
        name = shp.Name
        select(shp)
        out = modal_later(lambda w: w.reject() if w is not None else None, 500)
        run("Std_Delete")
        process()
        assert out.get("value") is None and "error" not in out, out
        assert name not in [o.Name for o in doc.Objects]
        assert surf.ViewObject.Visibility
        doc.removeObject(surf.Name)
        doc.recompute()

    @check("a failed surface keeps its source visible and says why in one line")
    def _():
        sphere = doc.addObject("Part::Sphere", "Sphere")
        doc.recompute()
        report_view().clear()
        select(sphere)
        run("Subdiv_SurfaceFromSelection")
        surf = doc.Objects[-1]
        assert not surf.isValid()
        assert sphere.ViewObject.Visibility, "the sphere was hidden"
        text = report_text()
        lines = report_lines()
        # one line, naming the object and the reason; no traceback, no internal TypeError
        assert len(lines) == 1, text
        assert lines[0].startswith(f"{surf.Label}: ") and \
            "curved faces cannot be a cage" in lines[0], text
        assert "curved faces cannot be a cage" in surf.Status, surf.Status
        assert "Traceback" not in text and "undefined curve type" not in text, text
        shot("failed_surface_source_shown")
        # the same once more for a recompute of that object alone, and for a document recompute
        report_view().clear()
        surf.touch()
        surf.recompute()
        again = report_lines()
        report_view().clear()
        surf.touch()
        doc.recompute()
        third = report_lines()
        assert again == lines and third == lines, (again, third, lines)
        assert not surf.isValid() and "Invalid" in surf.State, surf.State
        # the report view shows other errors again afterwards
        FreeCAD.Console.PrintError("an error printed after the failure\n")
        assert "an error printed after the failure" in report_text()
        report_view().clear()
        doc.removeObject(surf.Name)
        doc.removeObject(sphere.Name)
        doc.recompute()
        return text

    @check("a failed B-rep conversion keeps its surface visible and says why in one line")
    def _():
        import SubdivWorkbench as sw
        from SubdivWorkbench.app import primitives
        pts, faces = primitives.cube(1e-7)          # below what OCCT's tolerances can sew
        tiny = sw.make_subdiv_surface(points=pts, faces=faces, levels=1, doc=doc)
        assert tiny.isValid(), tiny.Status
        before = {o.Name for o in doc.Objects}
        report_view().clear()
        select(tiny)
        run("Subdiv_ToShape")
        made = [doc.getObject(n) for n in {o.Name for o in doc.Objects} - before]
        assert len(made) == 1 and not made[0].isValid(), [o.Name for o in made]
        assert tiny.ViewObject.Visibility, "the surface was hidden"
        lines = report_lines()
        assert len(lines) == 1 and lines[0].startswith(f"{made[0].Label}: recompute failed: ") \
            and "too small" in lines[0], lines
        doc.removeObject(made[0].Name)
        doc.removeObject(tiny.Name)
        doc.recompute()
        return lines

    @check("DebugTracebacks shows the full traceback")
    def _():
        surf = state["surf"]
        report_view().clear()
        prefs.set("DebugTracebacks", True)
        try:
            surf.Levels = 1
            surf.Scheme = "loop"        # a quad cage: loop refuses it
            doc.recompute()
            text = report_text()
            assert "Traceback" in text and ("build_cage" in text or "_compute" in text), text
        finally:
            prefs.reset("DebugTracebacks")
            surf.Scheme = "catmull-clark"
            surf.Levels = 2
            doc.recompute()
        assert surf.isValid(), surf.Status
        return len(text.splitlines())

    @check("ignored values: one note in Status and the report view; colours follow the scheme")
    def _():
        surf = state["surf"]
        import SubdivWorkbench as sw
        edges = view_surface.stored_edges(surf)
        e = tuple(edges[0].tolist())
        report_view().clear()
        sw.set_knot_spacing(surf, [e], 0.0)            # a crease under NURSS only
        for _ in range(3):
            surf.touch()
            doc.recompute()
        text = report_text()
        assert text.count("knot spacings are ignored by catmull-clark") == 1, text
        assert "UserWarning" not in text, text
        assert "knot spacings are ignored" in surf.Status, surf.Status
        mat = surf.ViewObject.Proxy.material.diffuseColor

        def colour(k):
            return tuple(round(c, 3) for c in mat[k].getValue())
        plain = tuple(round(c, 3) for c in prefs.colour("CageColour"))
        crease = tuple(round(c, 3) for c in prefs.colour("CreaseColour"))
        assert colour(0) == plain, (colour(0), plain)
        report_view().clear()
        surf.Scheme = "nurss-cubic"
        doc.recompute()
        assert colour(0) == crease, colour(0)
        assert "ignored" not in surf.Status, surf.Status
        sw.set_sharpness(surf, [e], float("inf"))
        sw.set_knot_spacing(surf, [e], None)
        text = report_text()
        assert text.count("sharpness values are ignored by nurss-cubic") == 1, text
        assert colour(0) == plain, colour(0)      # sharpness: not a NURSS notion
        surf.Scheme = "catmull-clark"
        doc.recompute()
        assert colour(0) == crease, colour(0)
        sw.set_sharpness(surf, [e], None)
        return surf.Status

    @check("long work shows progress; Cancel keeps the previous result")
    def _():
        surf = state["surf"]
        prefs.set("ProgressPoints", 0)
        progress_dialog.SHOW_AFTER_MS = 0
        seen = {}

        def press_cancel(tries=[0]):
            rep = progress_dialog.ACTIVE
            if rep is None or not rep.dialog.isVisible():
                tries[0] += 1
                if tries[0] < 2000:
                    QtCore.QTimer.singleShot(5, press_cancel)
                return
            tries[0] = 0
            dlg = rep.dialog
            if SHOTS and dlg.labelText().startswith("Scheme analysis") and "shot" not in seen:
                if "waited" not in seen:           # let the dialog paint (analysis: seconds)
                    seen["waited"] = True
                    QtCore.QTimer.singleShot(300, press_cancel)
                    return
                seen["shot"] = os.path.join(SHOTS, "progress.png")
                QtGui.QApplication.primaryScreen().grabWindow(0).save(seen["shot"])
            seen["visible"] = dlg.isVisible()
            seen["label"] = dlg.labelText()
            button = [b for b in dlg.findChildren(QtGui.QPushButton)][0]
            seen["button"] = button.text()
            click(button)
        try:
            select(surf)
            level, facets, undo = surf.Levels, surf.Mesh.CountFacets, doc.UndoCount
            QtCore.QTimer.singleShot(0, press_cancel)
            run("Subdiv_LevelUp")
            process()
            assert seen.get("visible"), seen
            assert surf.Levels == level and surf.Mesh.CountFacets == facets, \
                (surf.Levels, surf.Mesh.CountFacets, facets)
            assert surf.isValid() and "Cancelled" not in surf.Status, surf.Status
            assert doc.UndoCount == undo, (doc.UndoCount, undo)
            assert progress_dialog.ACTIVE is None
            # without a cancel the same command goes through
            run("Subdiv_LevelUp")
            assert surf.Levels == level + 1 and surf.Mesh.CountFacets == 4 * facets
            doc.undo()
            doc.recompute()
            # Convert to B-rep, cancelled: no new object, the surface stays as it was shown
            shown, n_objects, undo = surf.ViewObject.Visibility, len(doc.Objects), doc.UndoCount
            seen.clear()
            select(surf)
            QtCore.QTimer.singleShot(0, press_cancel)
            run("Subdiv_ToShape")
            assert seen.get("visible"), seen
            assert len(doc.Objects) == n_objects and doc.UndoCount == undo, \
                [o.Name for o in doc.Objects]
            assert surf.ViewObject.Visibility == shown
            # Scheme analysis, cancelled: no report
            from SubdivWorkbench.gui import curve_commands
            curve_commands.ask_scheme = lambda choices: "catmull-clark"
            seen.clear()
            QtCore.QTimer.singleShot(0, press_cancel)
            result = curve_commands._COMMANDS["Subdiv_AnalyseScheme"].Activated()
            assert seen.get("visible") and result is None, (seen, result)
            assert "Cancelled: catmull-clark" in report_text()
        finally:
            prefs.reset("ProgressPoints")
            progress_dialog.SHOW_AFTER_MS = 800
        return seen

    @check("Edit > Preferences > Subdivision shows and saves the preferences")
    def _():
        def inspect(dlg):
            pages = [w for w in dlg.findChildren(QtGui.QSpinBox) if w.objectName() ==
                     "PreviewLevel"]
            assert pages, "no PreviewLevel field in the preferences dialog"
            box = pages[0]
            page = box.parentWidget().parentWidget()
            # show our page: pick the Subdivision group in the dialog's group list
            for lst in dlg.findChildren(QtGui.QListWidget):
                for i in range(lst.count()):
                    if lst.item(i).text() == "Subdivision":
                        lst.setCurrentRow(i)
            for view in dlg.findChildren(QtGui.QAbstractItemView):     # FreeCAD 1.0: a tree
                model = view.model()
                if model is None or isinstance(view, QtGui.QListWidget) or \
                        model.rowCount() == 0:
                    continue
                hits = model.match(model.index(0, 0), QtCore.Qt.DisplayRole, "Subdivision", 1,
                                   QtCore.Qt.MatchRecursive | QtCore.Qt.MatchExactly)
                if hits:
                    view.setCurrentIndex(hits[0])
                    view.clicked.emit(hits[0])
            process()
            info = {"value": box.value(), "visible": box.isVisible(),
                    "fields": sorted(w.objectName() for w in page.findChildren(QtGui.QWidget)
                                     if w.objectName() in prefs.DEFAULTS)}
            if SHOTS:
                dlg.grab().save(os.path.join(SHOTS, "preferences.png"))
            box.setValue(3)
            ok = [b for b in dlg.findChildren(QtGui.QPushButton)
                  if b.text().replace("&", "") == "OK"][0]
            click(ok)
            return info
        out = modal_later(inspect, 800)
        FreeCADGui.runCommand("Std_DlgPreferences", 0)
        process()
        assert "error" not in out, out.get("error")
        info = out["value"]
        assert info["value"] == 2 and info["visible"], info
        assert set(info["fields"]) == set(prefs.DEFAULTS), info["fields"]
        value = FreeCAD.ParamGet(prefs.PATH).GetInt("PreviewLevel", -1)
        prefs.reset("PreviewLevel")
        assert value == 3, value
        return info

    @check("menu: groups with separators, primitives and cage-file sub-menus; distinct icons")
    def _():
        bar = FreeCADGui.getMainWindow().menuBar()
        menus = [m for m in bar.findChildren(QtGui.QMenu)
                 if m.title().replace("&", "") == "Subdivision"]
        assert menus, [m.title() for m in bar.findChildren(QtGui.QMenu)]
        actions = menus[0].actions()
        separators = sum(1 for a in actions if a.isSeparator())
        subs = {a.text(): [b.text() for b in a.menu().actions()] for a in actions if a.menu()}
        assert separators >= 4, separators
        assert "Cage primitives" in subs and len(subs["Cage primitives"]) == 4, subs
        assert subs.get("Cage files") == ["Import cage...", "Export cage..."], subs
        top = [a.text() for a in actions if not a.isSeparator() and not a.menu()]
        assert len(top) <= 12, top
        icons = {c: FreeCADGui.Command.get(c).getInfo()["pixmap"]
                 for c in ("Subdiv_ToShape", "Subdiv_Export", "Subdiv_ExportShape",
                           "Subdiv_SurfaceFromSelection")}
        assert len(set(icons.values())) == 4, icons
        return {"top": top, "subs": subs, "separators": separators}

    @check("export dialogs open in FreeCAD's last-used folder")
    def _():
        folder = tempfile.mkdtemp(prefix="subdiv-last-")
        FreeCAD.ParamGet(commands.FILE_DIALOG_PARAM[0]).SetString(commands.FILE_DIALOG_PARAM[1],
                                                                  folder)

        def look(dlg):
            assert isinstance(dlg, QtGui.QFileDialog), dlg
            where = dlg.directory().absolutePath()
            dlg.reject()
            return where
        out = modal_later(look)
        path = commands.ask_export_path(state["surf"])
        assert "error" not in out, out.get("error")
        assert path is None
        assert os.path.realpath(out["value"]) == os.path.realpath(folder), (out, folder)
        return out["value"]

    @check("primitive panel: Quantity fields, scheme choice, tooltips, fits the combo view")
    def _():
        run("Subdiv_CageTorus")
        panel = panels.ACTIVE
        assert isinstance(panel, panels.PrimitivePanel), panel
        process()
        classes = {n: b.metaObject().className() for n, b in panel.fields.items()}
        assert classes["major_radius"] == "Gui::QuantitySpinBox", classes
        assert all(b.toolTip() for b in panel.fields.values())
        width = panel.form.width()
        need = panel.form.minimumSizeHint().width()
        assert need <= 264, need           # FreeCAD's default combo view width
        panel.set_values(major_radius=12.0, minor_radius=2.0, sides=6, rings=3, levels=1,
                         scheme="doo-sabin")
        text = panel.fields["major_radius"].text()
        assert "mm" in text, text
        panel.accept()
        process()
        obj = panel.created
        assert obj.isValid() and obj.Scheme == "doo-sabin", obj.Status
        assert max(abs(p.x) for p in obj.CagePoints) > 13.9      # 12 + 2
        return {"width": width, "need": need, "text": text}

    @check("panels and commands on a document without undo leave no undo step open")
    def _():
        quiet = FreeCAD.newDocument("NoUndo")
        quiet.UndoMode = 0
        process()
        run("Subdiv_CageCube")
        panel = panels.ACTIVE
        assert isinstance(panel, panels.PrimitivePanel), panel
        panel.accept()                           # panels.transaction
        process()
        cube = panel.created
        assert cube is not None and cube.isValid() and cube.Document == quiet, cube
        open_after_panel = FreeCAD.getActiveTransaction()
        level = cube.Levels
        select(cube)
        run("Subdiv_LevelUp")                    # commands.cancellable_step
        open_after_command = FreeCAD.getActiveTransaction()
        levels = cube.Levels
        FreeCAD.closeDocument(quiet.Name)
        process()
        assert open_after_panel is None and open_after_command is None, \
            (open_after_panel, open_after_command)
        assert levels == level + 1, (levels, level)
        # the document with undo records its own step, named after the command
        FreeCAD.setActiveDocument(doc.Name)
        FreeCADGui.setActiveDocument(doc.Name)
        process()
        before = {o.Name for o in doc.Objects}
        run("Subdiv_CagePlane")
        plane_panel = panels.ACTIVE
        plane_panel.accept()
        process()
        made = {o.Name for o in doc.Objects} - before
        assert made and doc.UndoNames[0] == "Create cage primitive", (made, doc.UndoNames[:3])
        assert FreeCAD.getActiveTransaction() is None
        doc.undo()
        process()
        assert not made & {o.Name for o in doc.Objects}, made
        return doc.UndoNames[:2]

    @check("Flat Lines draws the refined quads, not the triangle split")
    def _():
        import SubdivWorkbench as sw
        from SubdivWorkbench.app import primitives
        pts, faces = primitives.cube(10.0)
        cube = sw.make_subdiv_surface(points=pts, faces=faces, levels=1, doc=doc)
        vobj = cube.ViewObject
        vobj.ShowCage = False
        vobj.DisplayMode = "Flat Lines"          # what the user picks (View > Draw style)
        process()
        node = vobj.Proxy.polygons
        assert node is not None and node.switch.whichChild.getValue() == 1

        def edge_count():
            return len(node.lines.coordIndex.getValues()) // 3
        # level 1: 24 quads, 48 edges (the Mesh has 48 triangles, 72 triangle edges)
        assert edge_count() == 48 and cube.Mesh.CountFacets == 48, edge_count()
        for o in doc.Objects:
            if o != cube:
                o.ViewObject.Visibility = False
        path, drawn = shot("flat_lines_quads")
        cube.Levels = 2
        doc.recompute()
        assert edge_count() == 192, edge_count()            # 96 quads
        cube.Scheme = "doo-sabin"
        doc.recompute()
        # Doo-Sabin: every refined vertex of a closed cage has valence 4, so E = 2 V
        n_v = cube.Mesh.CountPoints
        assert edge_count() == 2 * n_v, (edge_count(), n_v)
        for o in doc.Objects:
            o.ViewObject.Visibility = o.Name in (state["shape"].Name, state["curve"].Name)
        doc.removeObject(cube.Name)
        doc.recompute()
        return [path, drawn]

    @check("opening a saved document does not mark it modified; results stay visible")
    def _():
        path = os.path.join(tempfile.mkdtemp(), "polish.FCStd")
        names = state["shape"].Name, state["curve"].Name
        doc.saveAs(path)
        FreeCAD.closeDocument(doc.Name)
        process()
        again = FreeCAD.openDocument(path)
        for _ in range(5):
            process()
        gdoc = FreeCADGui.getDocument(again.Name)
        shp, curve = (again.getObject(n) for n in names)
        assert type(shp.ViewObject.Proxy).__name__ == "ViewProviderSubdivShape"
        assert shp.ViewObject.DisplayMode == "Flat Lines" and shp.ViewObject.Visibility
        assert curve.ViewObject.Visibility
        assert not gdoc.Modified, "the reopened document is marked modified"
        FreeCAD.closeDocument(again.Name)
        # a document made headless (no view providers saved, a surface among its objects) opens
        # unmodified as well
        headless = os.path.join(os.path.dirname(path), "headless.FCStd")
        maker = os.path.join(os.path.dirname(path), "make_headless.py")
        with open(maker, "w") as f:
            f.write(HEADLESS.format(path=headless))
        import subprocess
        # a plain environment: what FreeCAD's GUI sets for itself makes freecadcmd 1.0 crash
        env = {k: v for k, v in os.environ.items()
               if k in ("PATH", "HOME", "FREECAD_USER_HOME", "LANG", "TMPDIR")}
        run_ = subprocess.run(["freecadcmd", maker], capture_output=True, text=True,
                              timeout=120, env=env)
        assert os.path.exists(headless), run_.stdout + run_.stderr
        other = FreeCAD.openDocument(headless)
        for _ in range(5):
            process()
        kinds = sorted(type(o.ViewObject.Proxy).__name__ for o in other.Objects
                       if o.TypeId.endswith("Python"))
        assert kinds == ["ViewProviderSubdivCurve", "ViewProviderSubdivShape",
                         "ViewProviderSubdivSurface"], kinds
        modes = [o.ViewObject.DisplayMode for o in other.Objects if o.TypeId.endswith("Python")]
        assert all(modes), modes
        # the surface's view properties were added on opening (ShowCage, CageLineWidth)
        cube = [o for o in other.Objects if o.TypeId == "Mesh::FeaturePython"][0]
        assert cube.ViewObject.ShowCage and cube.ViewObject.CageLineWidth == 2.0
        assert not FreeCADGui.getDocument(other.Name).Modified, "headless document modified"
        FreeCAD.closeDocument(other.Name)
        return [path, headless, modes]

    @check("translations in resources/translations are loaded for the user's language")
    def _():
        # FreeCAD (re)loads <name>_<language>.qm of every language path for the active language
        # (English here: "en"); a made-up English "translation" shows the path is read
        import sys
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        from qm_writer import write_qm
        from SubdivWorkbench.gui import TRANSLATIONS
        path = os.path.join(TRANSLATIONS, "SubdivWorkbench_en.qm")
        assert not os.path.exists(path), path
        write_qm(path, {("Subdiv_SurfaceFromSelection", "Subdivision surface"):
                        "Subdivision surface (en.qm)"}, "en")
        try:
            FreeCADGui.updateLocale()
            process()
            text = FreeCAD.Qt.translate("Subdiv_SurfaceFromSelection", "Subdivision surface")
        finally:
            os.remove(path)
            FreeCADGui.updateLocale()
            process()
        assert text == "Subdivision surface (en.qm)", text
        return text       # (Qt keeps a loaded translator: this check runs last)
except Exception:
    results["script"] = [False, traceback.format_exc()]
finally:
    with open(RESULT, "w") as f:
        json.dump(results, f, indent=1)
    QtGui.QApplication.instance().quit()
