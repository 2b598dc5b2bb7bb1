"""Cage edit mode as a person uses it, inside a real FreeCAD window (``freecad`` under xvfb-run).

Every pick is a real mouse event (QMouseEvent sent to the 3D view's GL widget) at the screen
position of a known cage element (``view.getPointOnScreen``); no ``Selection.addSelection``
stands in for a click. Writes ``{check: [ok, detail]}`` to ``$SUBDIV_GUI_RESULT``; screenshots of
each step go to ``$SUBDIV_GUI_SHOTS``.
"""

import contextlib
import json
import math
import os
import subprocess
import time
import traceback

import FreeCAD
import FreeCADGui
from PySide import QtCore, QtGui

RESULT = os.environ["SUBDIV_GUI_RESULT"]
SHOTS = os.environ.get("SUBDIV_GUI_SHOTS")
results = {}
Qt = QtCore.Qt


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
        time.sleep(0.01)


def shot(name):
    if SHOTS:
        FreeCADGui.ActiveDocument.ActiveView.saveImage(os.path.join(SHOTS, name + ".png"),
                                                      800, 600, "White")


def selection():
    return sorted(n for s in FreeCADGui.Selection.getSelectionEx() for n in s.SubElementNames)


def points(obj):
    return [tuple(p) for p in obj.CagePoints]


def mesh_points_of(obj):
    return [(p.x, p.y, p.z) for p in obj.Mesh.Points]


# ---- real mouse events on the 3D view -----------------------------------------------------------
def gl():
    return FreeCADGui.ActiveDocument.ActiveView.graphicsView().viewport()


def qt_pos(xy):
    """Coin pixel position (what getPointOnScreen gives: device pixels, y up) -> widget point."""
    view = FreeCADGui.ActiveDocument.ActiveView
    size = view.getSize()
    w = gl()
    return QtCore.QPoint(int(round(xy[0] * w.width() / size[0])),
                         int(round((size[1] - 1 - xy[1]) * w.height() / size[1])))


def on_screen(p):
    return tuple(FreeCADGui.ActiveDocument.ActiveView.getPointOnScreen(FreeCAD.Vector(*p)))


def mouse(kind, xy, mods=Qt.NoModifier, held=False):
    types = {"move": QtCore.QEvent.MouseMove, "press": QtCore.QEvent.MouseButtonPress,
             "release": QtCore.QEvent.MouseButtonRelease}
    button = Qt.NoButton if kind == "move" else Qt.LeftButton
    buttons = Qt.LeftButton if (kind == "press" or (kind == "move" and held)) else Qt.NoButton
    w = gl()
    q = qt_pos(xy)
    QtGui.QApplication.sendEvent(w, QtGui.QMouseEvent(types[kind], q, w.mapToGlobal(q), button,
                                                      buttons, mods))
    process(2)


def click(p, mods=Qt.NoModifier):
    xy = on_screen(p)
    mouse("move", xy, mods)
    mouse("press", xy, mods)
    mouse("release", xy, mods)


def drag(a, b, steps=6, mods=Qt.NoModifier, during=None):
    """Press at screen ``a``, move in steps to ``b``, release (Coin pixel positions)."""
    mouse("move", a, mods)
    mouse("press", a, mods)
    for k in range(1, steps + 1):
        t = k / steps
        mouse("move", (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])), mods, held=True)
        if during is not None and k == steps // 2:
            during()
    mouse("release", b, mods)
    settle()


def x_screen(xy):
    """Coin pixel position -> X screen pixel, where xdotool puts the pointer."""
    w = gl()
    dpr = w.devicePixelRatioF()
    o = w.mapToGlobal(QtCore.QPoint(0, 0))
    height = FreeCADGui.ActiveDocument.ActiveView.getSize()[1]
    return str(int(round(o.x() * dpr + xy[0]))), str(int(round(o.y() * dpr + height - 1 - xy[1])))


def xdo(*steps):
    """Run ``xdotool`` with these steps: events from the X server, as a mouse makes them, read
    by Qt's event loop, which runs meanwhile."""
    proc = subprocess.Popen(["xdotool"] + [str(s) for s in steps])
    end = time.monotonic() + 30
    while proc.poll() is None and time.monotonic() < end:
        process(1)
    assert proc.poll() == 0, ("xdotool", proc.poll())
    settle()


def settle(timeout=3.0):
    """Let the editors see the release (a held dragger is read every POLL_MS) before checking."""
    from SubdivWorkbench.gui import cage_editor
    end = time.monotonic() + timeout
    process(2)
    while time.monotonic() < end:
        editors = [getattr(getattr(o.ViewObject, "Proxy", None), "editor", None)
                   for o in FreeCAD.ActiveDocument.Objects]
        if not any(e is not None and e.dragger.dragging for e in editors):
            break
        time.sleep(cage_editor.POLL_MS / 1000.0)
        process(1)
    process(2)


def type_into(widget, text):
    """Select all and type ``text`` + Enter as key events (what a person types)."""
    widget.setFocus()
    widget.selectAll()
    for ch in text:
        key = QtGui.QKeySequence(ch)[0] if ch.strip() else Qt.Key_Space
        for t in (QtCore.QEvent.KeyPress, QtCore.QEvent.KeyRelease):
            QtGui.QApplication.sendEvent(widget, QtGui.QKeyEvent(t, key, Qt.NoModifier, ch))
    for t in (QtCore.QEvent.KeyPress, QtCore.QEvent.KeyRelease):
        QtGui.QApplication.sendEvent(widget, QtGui.QKeyEvent(t, Qt.Key_Return, Qt.NoModifier))
    process()


try:
    FreeCADGui.activateWorkbench("SubdivWorkbenchGui")
    FreeCADGui.getMainWindow().showMaximized()
    process(10)
    import SubdivWorkbench as sw
    from SubdivWorkbench.gui import cage_editor, panels, view_surface
    doc = FreeCAD.newDocument("CageEdit")
    doc.UndoMode = 1
    surf = sw.make_cage_primitive("cube", doc=doc, levels=2)
    doc.recompute()
    view = FreeCADGui.ActiveDocument.ActiveView
    view.viewIsometric()
    FreeCADGui.SendMsgToActiveView("ViewFit")
    process(5)
    P = points(surf)
    EDGES = view_surface.stored_edges(surf).tolist()
    FACES = cage_editor.cage_faces(surf)

    def mid(i, j, t=0.5):
        return tuple(a + t * (b - a) for a, b in zip(P[i], P[j]))

    def centre(f):
        return tuple(sum(P[v][c] for v in f) / len(f) for c in range(3))

    def visible_vertex():
        """The cage vertex nearest the eye (drawn on top, not hidden by the surface)."""
        d = view.getViewDirection()
        return min(range(len(P)), key=lambda i: P[i][0] * d.x + P[i][1] * d.y + P[i][2] * d.z)

    V = visible_vertex()
    # an edge and a face at the front vertex
    E = next(k for k, e in enumerate(EDGES) if V in e)
    F = next(k for k, f in enumerate(FACES) if V in f)

    def tree_item(label):
        """The model tree's widget and the item showing ``label``."""
        for tree in FreeCADGui.getMainWindow().findChildren(QtGui.QTreeWidget):
            hits = tree.findItems(label, Qt.MatchExactly | Qt.MatchRecursive)
            if hits and tree.isVisible():
                return tree, hits[0]
        raise AssertionError(f"no visible tree item {label!r}")

    @check("edit mode: double-click in the tree; cage overlay over the surface, panel open")
    def _():
        shot("cage_00_before_edit")
        tree, item = tree_item(surf.Label)
        tree.scrollToItem(item)
        process()
        at = tree.visualItemRect(item).center()
        w = tree.viewport()
        for t in (QtCore.QEvent.MouseButtonPress, QtCore.QEvent.MouseButtonRelease,
                  QtCore.QEvent.MouseButtonDblClick, QtCore.QEvent.MouseButtonRelease):
            held = Qt.NoButton if t == QtCore.QEvent.MouseButtonRelease else Qt.LeftButton
            QtGui.QApplication.sendEvent(w, QtGui.QMouseEvent(t, at, w.mapToGlobal(at),
                                                              Qt.LeftButton, held,
                                                              Qt.NoModifier))
            process(2)
        process(5)
        FreeCADGui.Selection.clearSelection()
        vp = surf.ViewObject.Proxy
        assert vp.editor is not None and isinstance(panels.ACTIVE, type(vp.editor.panel))
        assert vp.switch.whichChild.getValue() == -1          # the plain cage gives way
        shot("cage_01_edit_mode")
        # the command keeps its internal name (saved toolbars) and shows the mode's name
        texts = {a.text().replace("&", "") for a in
                 FreeCADGui.getMainWindow().findChildren(QtGui.QAction)
                 if a.objectName() == "Subdiv_EditEdges"}
        assert texts == {"Edit cage"}, texts
        assert vp.editor.panel.form.windowTitle() == "Edit cage"
        return view.getSize()

    editor = surf.ViewObject.Proxy.editor
    panel = panels.ACTIVE

    @check("click a vertex selects exactly Vertex<k> (numbered from 1)")
    def _():
        FreeCADGui.Selection.clearSelection()
        click(P[V])
        assert selection() == [f"Vertex{V + 1}"], selection()
        assert editor.overlay.selected["Vertex"] == {V}
        shot("cage_02_vertex_picked")
        return selection()

    @check("click an edge selects exactly Edge<k>")
    def _():
        i, j = EDGES[E]
        click(mid(i, j, 0.4))
        assert selection() == [f"Edge{E + 1}"], (selection(), E)
        shot("cage_03_edge_picked")
        return selection()

    @check("click a face selects exactly Face<k>")
    def _():
        click(centre(FACES[F]))
        assert selection() == [f"Face{F + 1}"], (selection(), F)
        assert editor.overlay.marks["selected"].coordIndex.getNum() == len(FACES[F]) + 1
        shot("cage_04_face_picked")
        return selection()

    @check("Ctrl-click adds and removes")
    def _():
        i, j = EDGES[E]
        click(P[V], Qt.ControlModifier)
        click(mid(i, j, 0.4), Qt.ControlModifier)
        want = sorted([f"Face{F + 1}", f"Vertex{V + 1}", f"Edge{E + 1}"])
        assert selection() == want, selection()
        assert panel.selection_label.text().startswith("1 "), panel.selection_label.text()
        click(P[V], Qt.ControlModifier)                 # again: removed
        assert selection() == sorted([f"Face{F + 1}", f"Edge{E + 1}"]), selection()
        assert panel.selected_rows() == [E], panel.selected_rows()      # the list follows
        shot("cage_05_ctrl_click")
        return selection()

    @check("pre-selection highlight on hover")
    def _():
        FreeCADGui.Selection.clearSelection()
        mouse("move", on_screen(P[V]))
        pre = FreeCADGui.Selection.getPreselection()
        assert pre.SubElementNames == (f"Vertex{V + 1}",) or \
            list(pre.SubElementNames) == [f"Vertex{V + 1}"], pre.SubElementNames
        assert editor.overlay.preselected == ("Vertex", V)
        shot("cage_06_preselected")
        mouse("move", (3, 3))
        return list(pre.SubElementNames)

    @check("box selection selects the vertices inside the rectangle")
    def _():
        FreeCADGui.Selection.clearSelection()
        f = FACES[F]
        scr = [on_screen(P[v]) for v in f]
        xs, ys = [s[0] for s in scr], [s[1] for s in scr]
        panel.box_button.click()
        process()
        a = (min(xs) - 8, min(ys) - 8)
        b = (max(xs) + 8, max(ys) + 8)
        drag(a, b)
        inside = [i for i in range(len(P)) if a[0] <= on_screen(P[i])[0] <= b[0]
                  and a[1] <= on_screen(P[i])[1] <= b[1]]
        want = sorted(f"Vertex{i + 1}" for i in inside)
        assert set(f) <= set(inside)
        assert selection() == want, (selection(), want)
        assert not panel.box_button.isChecked()
        shot("cage_07_box_selected")
        return selection()

    @check("lasso selection selects the vertices inside the drawn path")
    def _():
        FreeCADGui.Selection.clearSelection()
        f = FACES[F]
        scr = [on_screen(P[v]) for v in f]
        cx, cy = (sum(s[0] for s in scr) / len(scr), sum(s[1] for s in scr) / len(scr))
        ring = [(cx + 1.25 * (x - cx), cy + 1.25 * (y - cy)) for x, y in scr]
        panel.lasso_button.click()
        process()
        mouse("move", ring[0])
        mouse("press", ring[0])
        for a, b in zip(ring, ring[1:] + ring[:1]):
            for t in (0.25, 0.5, 0.75, 1.0):
                mouse("move", (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])), held=True)
        if SHOTS:                       # the view's image with the lasso widget drawn over it
            path = os.path.join(SHOTS, "cage_07b_lasso_drawn.png")
            view.saveImage(path, gl().width(), gl().height(), "White")
            img = QtGui.QImage(path)
            band = editor._box["band"]
            painter = QtGui.QPainter(img)
            painter.drawPixmap(band.pos(), band.grab())
            painter.end()
            img.save(path)
        mouse("release", ring[0])

        def in_convex(q):               # the reference: same side of every edge
            sides = [(b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0])
                     for a, b in zip(ring, ring[1:] + ring[:1])]
            return all(s > 0 for s in sides) or all(s < 0 for s in sides)
        want = sorted(f"Vertex{i + 1}" for i in range(len(P)) if in_convex(on_screen(P[i])))
        assert {f"Vertex{v + 1}" for v in f} <= set(want)
        assert selection() == want, (selection(), want)
        assert not panel.lasso_button.isChecked()
        shot("cage_07c_lasso_selected")
        return selection()

    def ray(xy):
        """The mouse ray at Coin pixel ``xy``: a point on the focal plane, the view direction
        (FreeCAD's camera mapping, independent of the dragger)."""
        o = view.getPoint(int(round(xy[0])), int(round(xy[1])))
        d = view.getViewDirection()
        return (o.x, o.y, o.z), (d.x, d.y, d.z)

    def dot(a, b):
        return sum(x * y for x, y in zip(a, b))

    def on_axis(xy, axis):
        """Parameter t along the line through the origin with direction ``axis`` closest to the
        mouse ray (the translation a 1D dragger shows is a difference of two such t: for the
        orthographic camera it does not depend on where the line passes)."""
        o, d = ray(xy)
        aa, ad, dd = dot(axis, axis), dot(axis, d), dot(d, d)
        return (dot(o, axis) * dd - ad * dot(o, d)) / (aa * dd - ad * ad)

    def on_plane(xy, normal):
        """Where the mouse ray meets the plane through the origin with ``normal``."""
        o, d = ray(xy)
        s = -dot(o, normal) / dot(d, normal)
        return tuple(a + s * b for a, b in zip(o, d))

    def expected(a, b, fn, px=1.5):
        """(fn(b, a): what a drag from a to b gives, its spread over +-px at both ends: the Qt
        widget's integer positions at a fractional device pixel ratio)."""
        want = fn(b, a)
        spread = 0.0
        offsets = ((0, 0), (px, 0), (-px, 0), (0, px), (0, -px))
        for da in offsets:
            for db in offsets:
                got = fn((b[0] + db[0], b[1] + db[1]), (a[0] + da[0], a[1] + da[1]))
                spread = max(spread, math.dist(got, want))
        return want, spread

    class fast_clicks:
        """Within this block every press comes inside the double-click interval of the one
        before it (a fast user; FreeCAD's navigation styles hold such a press back until the
        release): set to 10 s, so the drag right after the click is such a press however busy
        the machine is."""
        def __enter__(self):
            self.was = QtGui.QApplication.doubleClickInterval()
            QtGui.QApplication.setDoubleClickInterval(10000)

        def __exit__(self, *exc):
            QtGui.QApplication.setDoubleClickInterval(self.was)

    @check("dragging a vertex moves exactly that point; surface follows live; undo restores")
    def _():
        out = {}
        d = editor.dragger
        params = FreeCAD.ParamGet("User parameter:BaseApp/Preferences/Mod/SubdivWorkbench")
        for fast in (False, True):
            FreeCADGui.Selection.clearSelection()
            panel.mode.setCurrentIndex(panel.mode.findData("x"))
            process()
            time.sleep(0.5)                  # past the double-click interval of the last press
            with fast_clicks() if fast else contextlib.nullcontext():
                click(P[V])
                assert selection() == [f"Vertex{V + 1}"], selection()
                assert d.visible() and d.mode == "x"
                size = d.size
                before_mesh = mesh_points_of(surf)
                undo = doc.UndoCount
                grab = tuple(a + (0.5 * size if c == 0 else 0) for c, a in enumerate(P[V]))
                to = tuple(a + (1.5 if c == 0 else 0) for c, a in enumerate(grab))
                a, b = on_screen(grab), on_screen(to)
                want, spread = expected(a, b, lambda q, r: (on_axis(q, (1, 0, 0))
                                                            - on_axis(r, (1, 0, 0)), 0, 0))
                live = {}
                if not fast:
                    time.sleep(0.5)          # the press comes after the double-click interval
                # the preview level cap (preference): level 1 while dragging, the full 2 on release
                params.SetInt("PreviewLevel", 1)
                full_facets = surf.Mesh.CountFacets

                def during():
                    live["mesh"] = mesh_points_of(surf)
                    live["updates"] = editor.live_updates
                    live["facets"] = surf.Mesh.CountFacets
                    # the live preview mid-drag (an offscreen render while the dragger is held
                    # does not disturb it: the drags that stopped were the navigation style's
                    # double-click hold, see cage_editor.CageEditor._pressed)
                    shot("cage_08_live_drag" + ("_fast" if fast else ""))
                updates = editor.live_updates
                drag(a, b, steps=8, during=during)
            params.RemInt("PreviewLevel")
            after = points(surf)
            moved = [i for i in range(len(P)) if math.dist(after[i], P[i]) > 1e-9]
            assert moved == [V], (fast, moved, d.dragging, list(d.delta()), editor.live_updates,
                                  bool(d.dragger.isActive.getValue()), a, b, panel.message)
            assert not d.active()
            delta = tuple(p - q for p, q in zip(after[V], P[V]))
            assert math.dist(delta, want) <= spread + 1e-6 and abs(delta[0]) > 1.0, \
                (delta, want, spread)
            assert live["updates"] > updates, live
            # the live surface is the preview level of the moved cage: 6 quads x 4 x 2 triangles,
            # its points pulled towards +x (the cube's level-1 points are symmetric about its centre)
            cx = sum(p[0] for p in P) / len(P)
            assert live["facets"] == 6 * 4 * 2, live["facets"]
            assert sum(p[0] for p in live["mesh"]) / len(live["mesh"]) > cx + 1e-3
            assert full_facets == 6 * 16 * 2 and surf.Mesh.CountFacets == full_facets
            assert surf.isValid(), surf.Status
            now_mesh = mesh_points_of(surf)
            assert len(now_mesh) == len(before_mesh)
            assert max(math.dist(p, q) for p, q in zip(now_mesh, before_mesh)) > 0.1
            assert doc.UndoCount == undo + 1, (undo, doc.UndoCount)
            assert selection() == [f"Vertex{V + 1}"], selection()      # the drag keeps it
            shot("cage_09_dragged" + ("_fast" if fast else ""))
            doc.undo()
            doc.recompute()
            process()
            assert points(surf) == P
            back = mesh_points_of(surf)
            assert max(math.dist(p, q) for p, q in zip(back, before_mesh)) < 1e-9
            out["x fast" if fast else "x"] = {"moved": delta, "expected": want, "spread": spread}
        shot("cage_10_undone")
        # in a plane: the XY dragger follows the mouse ray onto the plane z = const
        FreeCADGui.Selection.clearSelection()
        with fast_clicks():
            click(P[V])
            panel.mode.setCurrentIndex(panel.mode.findData("xy"))
            process()
            assert d.visible() and d.mode == "xy", d.mode
            off = 0.5 * d.size
            grab = (P[V][0] + off, P[V][1], P[V][2])       # on the x arm of the cross
            move = (-1.0, 2.0)
            to = (grab[0] + move[0], grab[1] + move[1], grab[2])
            a, b = on_screen(grab), on_screen(to)
            want, spread = expected(a, b, lambda q, r: tuple(
                x - y for x, y in zip(on_plane(q, (0, 0, 1)), on_plane(r, (0, 0, 1)))))
            undo = doc.UndoCount
            drag(a, b, steps=6)
        after = points(surf)
        moved = [i for i in range(len(P)) if math.dist(after[i], P[i]) > 1e-9]
        plane = tuple(p - q for p, q in zip(after[V], P[V]))
        assert moved == [V], moved
        assert abs(plane[2]) < 1e-9 and abs(want[2]) < 1e-9, (plane, want)
        assert math.dist(plane, want) <= spread + 1e-6 and math.dist(plane[:2], move) < 0.2, \
            (plane, want, spread)
        assert doc.UndoCount == undo + 1
        shot("cage_10a_dragged_in_plane")
        doc.undo()
        doc.recompute()
        process()
        assert points(surf) == P
        out["xy"] = {"moved": plane, "expected": want, "spread": spread}
        # along z (the 1D dragger turned onto z) and free (the default: a composite dragger,
        # grabbed on its x line)
        for mode, axis in (("z", (0, 0, 1)), ("free", (1, 0, 0))):
            FreeCADGui.Selection.clearSelection()
            panel.mode.setCurrentIndex(panel.mode.findData(mode))
            process()
            with fast_clicks():
                click(P[V])
                assert d.visible() and d.mode == mode, d.mode
                grab = tuple(p + 0.5 * d.size * c for p, c in zip(P[V], axis))
                to = tuple(p + 1.5 * c for p, c in zip(grab, axis))
                a, b = on_screen(grab), on_screen(to)
                want, spread = expected(a, b, lambda q, r: tuple(
                    (on_axis(q, axis) - on_axis(r, axis)) * c for c in axis))
                undo = doc.UndoCount
                drag(a, b, steps=6)
            after = points(surf)
            moved = [i for i in range(len(P)) if math.dist(after[i], P[i]) > 1e-9]
            delta = tuple(p - q for p, q in zip(after[V], P[V]))
            assert moved == [V], (mode, moved)
            # the free dragger's x line moves in x only up to float noise of Coin's projector
            assert math.dist(delta, want) <= spread + 1e-3 and abs(max(delta, key=abs)) > 1.0, \
                (mode, delta, want, spread)
            assert doc.UndoCount == undo + 1 and not d.active()
            doc.undo()
            doc.recompute()
            process()
            assert points(surf) == P
            out[mode] = {"moved": delta, "expected": want, "spread": spread}
        panel.mode.setCurrentIndex(panel.mode.findData("free"))
        return out

    @check("xdotool: click a vertex and drag its dragger at once (events from the X server)")
    def _():
        d = editor.dragger
        FreeCADGui.Selection.clearSelection()
        panel.mode.setCurrentIndex(panel.mode.findData("x"))
        process()
        time.sleep(0.5)
        undo = doc.UndoCount
        with fast_clicks():
            xdo("mousemove", *x_screen(on_screen(P[V])), "sleep", "0.2", "click", "1")
            assert selection() == [f"Vertex{V + 1}"], selection()
            assert d.visible() and d.mode == "x"
            size = d.size
            grab = tuple(a + (0.5 * size if c == 0 else 0) for c, a in enumerate(P[V]))
            to = tuple(a + (1.5 if c == 0 else 0) for c, a in enumerate(grab))
            a, b = on_screen(grab), on_screen(to)
            steps = ["mousemove", *x_screen(a), "sleep", "0.1", "mousedown", "1"]
            for k in range(1, 7):
                t = k / 6
                steps += ["sleep", "0.05", "mousemove",
                          *x_screen((a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])))]
            xdo(*(steps + ["sleep", "0.1", "mouseup", "1"]))
        after = points(surf)
        moved = [i for i in range(len(P)) if math.dist(after[i], P[i]) > 1e-9]
        assert moved == [V], (moved, d.dragging, d.active(), list(d.delta()))
        # X pixels -> Qt's logical positions -> Coin's: up to 2 px off either end
        want, spread = expected(a, b, lambda q, r: (on_axis(q, (1, 0, 0))
                                                    - on_axis(r, (1, 0, 0)), 0, 0), px=2.0)
        delta = tuple(p - q for p, q in zip(after[V], P[V]))
        assert math.dist(delta, want) <= spread + 1e-6 and abs(delta[0]) > 1.0, \
            (delta, want, spread)
        assert doc.UndoCount == undo + 1 and not d.active()
        assert selection() == [f"Vertex{V + 1}"], selection()
        shot("cage_09b_dragged_xdotool")
        doc.undo()
        doc.recompute()
        process()
        assert points(surf) == P
        # and a click on the dragger: the selection stays, nothing moves
        with fast_clicks():
            xdo("mousemove", *x_screen(on_screen(P[V])), "sleep", "0.2", "click", "1",
                "sleep", "0.2", "mousemove", *x_screen(a), "sleep", "0.1", "click", "1")
        assert selection() == [f"Vertex{V + 1}"], selection()
        assert points(surf) == P and doc.UndoCount == undo and not d.active()
        panel.mode.setCurrentIndex(panel.mode.findData("free"))
        return {"moved": delta, "expected": want, "spread": spread}

    @check("a click on the dragger keeps the selection and moves nothing")
    def _():
        d = editor.dragger
        out = []
        for fast in (False, True):
            FreeCADGui.Selection.clearSelection()
            panel.mode.setCurrentIndex(panel.mode.findData("x"))
            process()
            time.sleep(0.5)
            with fast_clicks() if fast else contextlib.nullcontext():
                click(P[V])
                assert selection() == [f"Vertex{V + 1}"], selection()
                undo = doc.UndoCount
                grab = tuple(a + (0.5 * d.size if c == 0 else 0) for c, a in enumerate(P[V]))
                if not fast:
                    time.sleep(0.5)
                click(grab)                  # press and release on the dragger's arm
                settle()
            assert selection() == [f"Vertex{V + 1}"], (fast, selection())
            assert points(surf) == P and doc.UndoCount == undo
            assert d.visible() and not d.active() and not d.dragging
            # the view is the navigation style's again: a click on another vertex selects it
            other = next(i for i in range(len(P)) if i != V and FACES[F].count(i))
            click(P[other])
            assert selection() == [f"Vertex{other + 1}"], (fast, selection())
            out.append(selection())
        shot("cage_10c_dragger_clicked")
        panel.mode.setCurrentIndex(panel.mode.findData("free"))
        return out

    @check("typed move with units: one undo step")
    def _():
        FreeCADGui.Selection.clearSelection()
        click(P[V])
        undo = doc.UndoCount
        type_into(panel.xyz[2], "2 cm")
        panel.move_by_button.click()
        process()
        after = points(surf)
        assert math.dist(after[V], (P[V][0], P[V][1], P[V][2] + 20.0)) < 1e-9, after[V]
        assert doc.UndoCount == undo + 1
        doc.undo()
        doc.recompute()
        # Move to: absolute coordinates of the selection's centroid (here the vertex)
        for field, text in zip(panel.xyz, ("12 mm", "-3 mm", "0.5 cm")):
            type_into(field, text)
        panel.move_to_button.click()
        process()
        assert math.dist(points(surf)[V], (12.0, -3.0, 5.0)) < 1e-9, points(surf)[V]
        assert doc.UndoCount == undo + 1
        doc.undo()
        doc.recompute()
        for field in panel.xyz:
            type_into(field, "0 mm")
        assert points(surf) == P
        return after[V]

    @check("scale / rotate about the centroid from the panel: one undo step")
    def _():
        FreeCADGui.Selection.clearSelection()
        click(centre(FACES[F]))
        undo = doc.UndoCount
        panel.scale.setValue(0.5)
        panel.axis.setCurrentIndex(0)
        type_into(panel.angle, "90 deg")
        panel.transform_button.click()
        process()
        assert panel.message == "", panel.message
        after = points(surf)
        c = centre(FACES[F])
        # independent reference: FreeCAD's own rotation about x, then the scale
        rot = FreeCAD.Rotation(FreeCAD.Vector(1, 0, 0), 90)
        for i in range(len(P)):
            if i in FACES[F]:
                r = rot.multVec(FreeCAD.Vector(*P[i]) - FreeCAD.Vector(*c)) * 0.5 + \
                    FreeCAD.Vector(*c)
                assert math.dist(after[i], tuple(r)) < 1e-9, (i, after[i], r)
            else:
                assert after[i] == P[i]
        assert doc.UndoCount == undo + 1
        shot("cage_10b_transformed")
        doc.undo()
        doc.recompute()
        process()
        panel.scale.setValue(1.0)
        type_into(panel.angle, "0 deg")
        assert points(surf) == P
        return after[FACES[F][0]]

    def counts():
        return len(surf.CagePoints), len(surf.CageFaceSizes)

    def edge_values():
        """Sharpness by the geometric edge (its two end points)."""
        pts = points(surf)
        out = {}
        for k, v in dict(surf.Sharpness).items():
            i, j = (int(x) for x in k.split("-"))
            out[tuple(sorted((pts[i], pts[j])))] = v
        return out

    @check("extrude / loop cut / delete through the panel buttons: counts, edge values kept")
    def _():
        # a sharp edge away from the faces we extrude
        far = next(k for k, e in enumerate(EDGES) if not set(e) & set(FACES[F]))
        sw.set_sharpness(surf, [tuple(EDGES[far])], float("inf"))
        values = edge_values()
        assert len(values) == 1
        out = {}
        FreeCADGui.Selection.clearSelection()
        click(centre(FACES[F]))
        assert selection() == [f"Face{F + 1}"], selection()
        undo = doc.UndoCount
        panel.extrude_button.click()
        process()
        assert panel.message == "", panel.message
        assert counts() == (12, 10), counts()            # 4 new points, 4 side faces
        assert edge_values() == values
        assert doc.UndoCount == undo + 1
        out["extrude"] = counts()
        shot("cage_11_extruded")
        doc.undo()
        doc.recompute()
        process()
        assert counts() == (8, 6)
        # loop cut across the ring of a side edge
        click(mid(*EDGES[E], 0.4))
        assert selection() == [f"Edge{E + 1}"], selection()
        panel.loop_cut_button.click()
        process()
        assert panel.message == "", panel.message
        assert counts() == (12, 10), counts()            # a ring of 4 quads split in two
        assert edge_values() == values
        out["loop cut"] = counts()
        shot("cage_12_loop_cut")
        doc.undo()
        doc.recompute()
        process()
        click(centre(FACES[F]))
        panel.delete_button.click()
        process()
        assert counts() == (8, 5), counts()
        assert edge_values() == values
        out["delete"] = counts()
        shot("cage_13_deleted")
        doc.undo()
        doc.recompute()
        process()
        assert counts() == (8, 6)
        return out

    @check("inset / split edge / merge through the panel buttons: counts, edge values kept")
    def _():
        values = edge_values()                     # the sharp edge away from face F
        assert len(values) == 1, values
        out = {}

        def sizes():
            return sorted(surf.CageFaceSizes)

        def back():
            doc.undo()
            doc.recompute()
            process()
            assert counts() == (8, 6) and points(surf) == P

        FreeCADGui.Selection.clearSelection()
        click(centre(FACES[F]))
        undo = doc.UndoCount
        panel.inset_button.click()
        process()
        assert panel.message == "", panel.message
        assert counts() == (12, 10) and sizes() == [4] * 10, (counts(), sizes())
        assert edge_values() == values and doc.UndoCount == undo + 1 and surf.isValid()
        out["inset"] = counts()
        shot("cage_13b_inset")
        back()
        click(mid(*EDGES[E], 0.4))
        assert selection() == [f"Edge{E + 1}"], selection()
        panel.split_button.click()
        process()
        assert panel.message == "", panel.message
        # the new point on the edge, at the panel's fraction; its two faces get a fifth corner
        assert counts() == (9, 6) and sizes() == [4, 4, 4, 4, 5, 5], (counts(), sizes())
        i, j = EDGES[E]
        t = float(panel.fraction.value())
        new = points(surf)[8]
        assert min(math.dist(new, mid(i, j, t)), math.dist(new, mid(j, i, t))) < 1e-9, new
        assert edge_values() == values and doc.UndoCount == undo + 1 and surf.isValid()
        out["split edge"] = counts()
        shot("cage_13c_split")
        back()
        # two vertices of an edge of face F, picked by click and Ctrl-click
        j = next(b if a == V else a for a, b in EDGES if V in (a, b)
                 and {a, b} <= set(FACES[F]))
        FreeCADGui.Selection.clearSelection()
        click(P[V])
        click(P[j], Qt.ControlModifier)
        assert selection() == sorted([f"Vertex{V + 1}", f"Vertex{j + 1}"]), selection()
        panel.merge_button.click()
        process()
        assert panel.message == "", panel.message
        # the edge collapses: its two quads become triangles
        assert counts() == (7, 6) and sizes() == [3, 3, 4, 4, 4, 4], (counts(), sizes())
        assert edge_values() == values and doc.UndoCount == undo + 1 and surf.isValid()
        out["merge"] = counts()
        shot("cage_13d_merged")
        back()
        return out

    @check("a refused operation says why and changes nothing")
    def _():
        FreeCADGui.Selection.clearSelection()
        click(P[V])
        undo = doc.UndoCount
        assert panel.extrude() is False                  # no faces selected
        assert "face" in panel.message.lower(), panel.message
        assert doc.UndoCount == undo and points(surf) == P
        return panel.message

    @check("panel fits the default combo view (264 px) and keeps in step after undo")
    def _():
        hint = panel.body.minimumSizeHint().width()
        from SubdivWorkbench.gui.cage_editor_panel import PANEL_WIDTH
        assert hint <= PANEL_WIDTH, hint
        form = panel.form
        assert form.width() <= 270, form.width()
        assert panel.scroll.horizontalScrollBar().maximum() == 0
        # no button text cut off at this width (the old edge panel's fault)
        cut = [(b.text(), b.width(), b.sizeHint().width())
               for b in panel.body.findChildren(QtGui.QPushButton)
               if b.isVisible() and b.width() < b.sizeHint().width()]
        assert not cut, cut
        # nor a group title (it sits an inset in from the frame, whose line shows on its right)
        metrics = [(g.title(), g.width(), g.fontMetrics().boundingRect(g.title()).width())
                   for g in panel.body.findChildren(QtGui.QGroupBox) if g.isVisible()]
        clipped = [m for m in metrics if m[2] + 24 > m[1]]
        assert metrics and not clipped, clipped
        if SHOTS:
            FreeCADGui.getMainWindow().grab().save(os.path.join(SHOTS, "cage_panel_window.png"))
            panel.body.grab().save(os.path.join(SHOTS, "cage_panel_body.png"))
        FreeCADGui.Selection.clearSelection()
        i, j = EDGES[E]
        click(mid(i, j, 0.4))
        panel.infinite.setChecked(True)
        assert panel.apply_sharpness()
        process()
        row = panel.list.item(E).text()
        assert "inf" in row, row
        panel.infinite.setChecked(False)
        FreeCADGui.Selection.clearSelection()
        click(mid(i, j, 0.4))                    # picking the edge shows its value
        assert panel.infinite.isChecked()
        doc.undo()
        process()
        row = panel.list.item(E).text()
        assert "inf" not in row, row
        assert not panel.infinite.isChecked() and panel.sharpness.value() == 0.0
        shot("cage_14_after_undo")
        return {"min width": hint, "form width": form.width(), "titles": metrics}

    @check("corner sharpness on a vertex and a hole on a face from the panel")
    def _():
        FreeCADGui.Selection.clearSelection()
        click(P[V])
        undo = doc.UndoCount
        panel.corner_infinite.setChecked(True)
        assert panel.apply_corner_button.isVisible()
        panel.apply_corner_button.click()
        process()
        assert dict(surf.CornerSharpness) == {str(V): "inf"}, dict(surf.CornerSharpness)
        facets = surf.Mesh.CountFacets
        FreeCADGui.Selection.clearSelection()
        click(centre(FACES[F]))
        panel.hole_button.click()
        process()
        assert list(surf.HoleFaces) == [F] and surf.isValid(), surf.Status
        assert surf.Mesh.CountFacets == facets * 5 // 6, (surf.Mesh.CountFacets, facets)
        shot("cage_14b_corner_and_hole")
        panel.hole_button.click()                 # again: shown again
        process()
        assert list(surf.HoleFaces) == [] and surf.Mesh.CountFacets == facets
        assert doc.UndoCount == undo + 3
        for _ in range(3):
            doc.undo()
        doc.recompute()
        process()
        assert dict(surf.CornerSharpness) == {}
        panel.corner_infinite.setChecked(False)

    @check("attributes follow the scheme")
    def _():
        shown = lambda w: not w.isHidden()    # noqa: E731
        assert shown(panel.sharpness) and shown(panel.corner) and not shown(panel.spacing)
        surf.Scheme = "nurss-cubic"
        doc.recompute()
        process()
        assert not shown(panel.sharpness) and not shown(panel.corner) and shown(panel.spacing)
        surf.Scheme = "catmull-clark"
        doc.recompute()
        process()
        assert shown(panel.sharpness)

    @check("close the panel: edit mode ends")
    def _():
        panel.accept()
        process()
        vp = surf.ViewObject.Proxy
        assert vp.editor is None and panels.ACTIVE is None
        assert surf.ViewObject.RootNode.findChild(editor.scene) < 0
        assert vp.switch.whichChild.getValue() == 0
        shot("cage_15_closed")

    @check("a Source-linked surface: detach from the panel, then the cage moves")
    def _():
        box = doc.addObject("Part::Box", "Box")
        doc.recompute()
        linked = sw.make_subdiv_surface(source=box, levels=1, doc=doc)
        assert linked.isValid(), linked.Status
        surf.ViewObject.Visibility = False
        FreeCADGui.SendMsgToActiveView("ViewFit")
        process()
        FreeCADGui.ActiveDocument.setEdit(linked.Name, 0)
        process(5)
        p2 = panels.ACTIVE
        ed = linked.ViewObject.Proxy.editor
        assert not p2.source_box.isHidden() and not p2.move_box.isEnabled()
        pts = points(linked)
        d = view.getViewDirection()
        front = min(range(len(pts)), key=lambda i: pts[i][0] * d.x + pts[i][1] * d.y
                    + pts[i][2] * d.z)
        click(pts[front])
        assert selection() == [f"Vertex{front + 1}"], selection()
        assert not ed.dragger.visible()                 # not movable while linked
        undo = doc.UndoCount
        p2.detach_button.click()
        process()
        assert linked.Source is None and len(linked.CagePoints) == 8 and linked.isValid()
        assert doc.UndoCount == undo + 1
        assert p2.source_box.isHidden() and p2.move_box.isEnabled()
        FreeCADGui.Selection.clearSelection()
        click(pts[front])
        assert ed.dragger.visible()
        shot("cage_16_detached")
        p2.accept()
        process()
        return linked.Status
except Exception:
    results["script"] = [False, traceback.format_exc()]
finally:
    with open(RESULT, "w") as f:
        json.dump(results, f, indent=1)
    QtGui.QApplication.instance().quit()
