"""Cage edit mode of a ``SubdivSurface``: the cage as pickable Coin nodes, a dragger, live drag.

While a surface is in edit mode its view provider shows a :class:`CageOverlay` (vertices as points,
edges as lines, faces translucent, all drawn on top of the limit surface, which is made
unpickable meanwhile) and a :class:`CageEditor` keeps the overlay in step with FreeCAD's
selection. Picks resolve to the sub-elements ``Vertex<k>``, ``Edge<k>`` and ``Face<k>``, numbered
from 1 (FreeCAD 1.0 drops an index 0 from element names): ``Vertex<k>`` is stored cage point k-1,
``Edge<k>`` row k-1 of :func:`~.view_surface.stored_edges` (the sorted undirected edges),
``Face<k>`` cage face k-1. They go through FreeCAD's normal selection (click, Ctrl-click), so
``FreeCADGui.Selection.getSelectionEx()`` shows them.

Moving: a Coin dragger sits at the centroid of the selected elements' vertices (free, along an
axis, or in a plane). While it is dragged the limit surface follows from the cached plan
(:class:`~SubdivWorkbench.app.live.LivePreview`, capped at the ``PreviewLevel`` preference;
:class:`~SubdivWorkbench.app.live.DragMesh` writes only the surface points the drag moves);
on release one call of the macro API moves the points (one undo step) and recomputes at the
full level.
"""

import re

import numpy as np

KINDS = ("Vertex", "Edge", "Face")
_NAME = re.compile(r"^(Vertex|Edge|Face)(\d*)$")

#: colours (r, g, b) of the overlay
COLOURS = {"vertex": (0.05, 0.05, 0.1), "face": (0.55, 0.65, 0.85),
           "selected": (1.0, 0.55, 0.0), "preselected": (0.95, 0.95, 0.3)}
FACE_TRANSPARENCY = 0.8
#: the dragger's size as a fraction of the cage's bounding-box diagonal
DRAGGER_SIZE = 0.12
#: dragger modes: name -> (dragger class, rotation of its local x (and y) axes)
MODES = ("free", "x", "y", "z", "xy", "yz", "zx")
#: how often a held dragger is read (ms): the live preview's update period at most
POLL_MS = 30


def element_name(kind, index):
    """``Vertex<k>`` / ``Edge<k>`` / ``Face<k>`` for the 0-based ``index`` (k = index + 1)."""
    if kind not in KINDS:
        raise ValueError(f"unknown cage element kind {kind!r}; use one of {KINDS}")
    return f"{kind}{int(index) + 1}"


def parse_element(name):
    """``(kind, 0-based index)`` of a cage element name, or None for a name that is not one
    (``Main``, a mesh ``Facet3``). A malformed cage name (``Edge``, ``Edge0``) raises ValueError."""
    m = _NAME.match(str(name))
    if m is None:
        return None
    kind, digits = m.groups()
    if not digits or int(digits) < 1:
        raise ValueError(f"cage element name {name!r}: elements are numbered from 1 "
                         f"({kind}1 is the first)")
    return kind, int(digits) - 1


def selected_elements(obj, drop_stale=False):
    """``{"Vertex": [...], "Edge": [...], "Face": [...]}`` (0-based, sorted) of ``obj`` in
    FreeCAD's selection. A cage name out of range raises ValueError; with ``drop_stale`` (the
    cage changed under the selection: an undo, a reshape) it is taken out of the selection and
    reported as a warning instead."""
    import FreeCAD
    import FreeCADGui
    out = {k: set() for k in KINDS}
    counts = element_counts(obj)
    stale = []
    for sel in FreeCADGui.Selection.getSelectionEx(obj.Document.Name):
        if sel.ObjectName != obj.Name:
            continue
        for sub in sel.SubElementNames:
            parsed = parse_element(sub)
            if parsed is None:
                continue
            kind, index = parsed
            if index >= counts[kind]:
                if not drop_stale:
                    raise ValueError(f"{obj.Label}: {sub} is not in the cage "
                                     f"({counts[kind]} {kind.lower()}s)")
                stale.append(sub)
                continue
            out[kind].add(index)
    for sub in stale:
        FreeCADGui.Selection.removeSelection(obj.Document.Name, obj.Name, sub)
    if stale:
        FreeCAD.Console.PrintWarning(f"{obj.Label}: {', '.join(stale)} no longer in the cage, "
                                     f"taken out of the selection\n")
    return {k: sorted(v) for k, v in out.items()}


def element_counts(obj):
    from .view_surface import stored_edges
    return {"Vertex": len(obj.CagePoints), "Edge": len(stored_edges(obj)),
            "Face": len(obj.CageFaceSizes)}


def cage_faces(obj):
    """The stored faces as a list of index lists (no validation beyond the sizes)."""
    sizes = np.array(obj.CageFaceSizes, dtype=np.int64)
    flat = np.array(obj.CageFaceIndices, dtype=np.int64)
    if len(sizes) == 0 or sizes.sum() != len(flat):
        return []
    return [a.tolist() for a in np.split(flat, np.cumsum(sizes)[:-1])]


def element_vertices(obj, elements):
    """Sorted cage vertex indices touched by ``elements`` (as from :func:`selected_elements`)."""
    from .view_surface import stored_edges
    ids = set(elements.get("Vertex", []))
    if elements.get("Edge"):
        ids.update(stored_edges(obj)[elements["Edge"]].ravel().tolist())
    if elements.get("Face"):
        faces = cage_faces(obj)
        for f in elements["Face"]:
            ids.update(faces[f])
    return sorted(ids)


def cage_points(obj):
    return np.array([tuple(p) for p in obj.CagePoints], dtype=float).reshape(-1, 3)


class CageOverlay:
    """The Coin nodes of the cage in edit mode (``root``), with per-element highlight colours."""

    def __init__(self):
        from pivy import coin
        self.root = coin.SoAnnotation()            # drawn over the limit surface
        pick = coin.SoPickStyle()
        pick.style = coin.SoPickStyle.SHAPE
        light = coin.SoLightModel()
        light.model = coin.SoLightModel.BASE_COLOR
        self.coords = coin.SoCoordinate3()
        for node in (pick, light, self.coords):
            self.root.addChild(node)

        def group(shape, binding, style=None):
            sep = coin.SoSeparator()
            mat = coin.SoMaterial()
            bind = coin.SoMaterialBinding()
            bind.value = binding
            for node in ([style] if style is not None else []) + [mat, bind, shape]:
                sep.addChild(node)
            self.root.addChild(sep)
            return mat

        self.faces = coin.SoIndexedFaceSet()
        self.face_material = group(self.faces, coin.SoMaterialBinding.OVERALL)
        self.face_material.diffuseColor = COLOURS["face"]
        self.face_material.transparency = FACE_TRANSPARENCY
        # selected / preselected faces: copies drawn in their colour (not pickable themselves)
        self.marks = {}
        for name in ("selected", "preselected"):
            sep = coin.SoSeparator()
            unpick = coin.SoPickStyle()
            unpick.style = coin.SoPickStyle.UNPICKABLE
            mat = coin.SoMaterial()
            mat.diffuseColor = COLOURS[name]
            mat.transparency = 0.45
            shape = coin.SoIndexedFaceSet()
            for node in (unpick, mat, shape):
                sep.addChild(node)
            self.root.addChild(sep)
            self.marks[name] = shape
        self.lines = coin.SoIndexedLineSet()
        self.line_style = coin.SoDrawStyle()
        self.line_style.lineWidth = 3
        self.line_material = group(self.lines, coin.SoMaterialBinding.PER_PART, self.line_style)
        self.points = coin.SoPointSet()
        self.point_style = coin.SoDrawStyle()
        self.point_style.pointSize = 9
        self.point_material = group(self.points, coin.SoMaterialBinding.PER_PART,
                                    self.point_style)
        self.selected = {k: set() for k in KINDS}
        self.preselected = None
        self.edges = np.zeros((0, 2), dtype=np.int64)
        self.edge_colours = []
        self.n_faces = 0
        self.face_list = []
        self.pts = np.zeros((0, 3))

    def rebuild(self, obj, edge_colours):
        """Topology and points from ``obj``'s stored cage; ``edge_colours`` one per edge."""
        from .view_surface import stored_edges
        pts = cage_points(obj)
        self.set_points(pts)
        edges = stored_edges(obj)
        if len(edges) and edges.max() >= len(pts):
            edges = np.zeros((0, 2), dtype=np.int64)
        self.edges = edges
        idx = np.concatenate([edges, -np.ones((len(edges), 1), dtype=np.int64)], axis=1).ravel()
        self.lines.coordIndex.setValues(0, len(idx), idx.tolist())
        self.lines.coordIndex.setNum(len(idx))
        faces = cage_faces(obj)
        if any(max(f, default=-1) >= len(pts) for f in faces):
            faces = []                       # a broken stored cage: no faces to pick
        self.n_faces = len(faces)
        self.face_list = faces
        flat = [v for f in faces for v in f + [-1]]
        self.faces.coordIndex.setValues(0, len(flat), flat)
        self.faces.coordIndex.setNum(len(flat))
        self.points.numPoints = len(pts)
        self.edge_colours = list(edge_colours)
        self.recolour()

    def set_points(self, pts):
        pts = np.ascontiguousarray(pts, dtype=float)
        self.pts = pts                               # what is drawn (picks read it)
        self.coords.point.setValues(0, len(pts), pts)
        self.coords.point.setNum(len(pts))

    def recolour(self):
        sel, pre = self.selected, self.preselected

        def colours(kind, n, base):
            out = [base(k) for k in range(n)]
            for k in sel[kind]:
                if k < n:
                    out[k] = COLOURS["selected"]
            if pre is not None and pre[0] == kind and pre[1] < n:
                out[pre[1]] = COLOURS["preselected"]
            return out or [COLOURS["vertex"]]

        n_pts = self.coords.point.getNum()
        for mat, kind, n, base in (
                (self.point_material, "Vertex", n_pts, lambda k: COLOURS["vertex"]),
                (self.line_material, "Edge", len(self.edges), lambda k: self.edge_colours[k])):
            c = colours(kind, n, base)
            mat.diffuseColor.setValues(0, len(c), c)
            mat.diffuseColor.setNum(len(c))
        pre_face = [pre[1]] if pre is not None and pre[0] == "Face" else []
        for name, ids in (("selected", sorted(sel["Face"])), ("preselected", pre_face)):
            flat = [v for k in ids if k < self.n_faces for v in self.face_list[k] + [-1]]
            shape = self.marks[name]
            shape.coordIndex.setValues(0, len(flat), flat)
            shape.coordIndex.setNum(len(flat))

    def edge_rows(self):
        """``{(i, j): row}`` of the drawn edges (made once per topology)."""
        if getattr(self, "_rows_for", None) is not self.edges:
            self._rows = {tuple(e): k for k, e in enumerate(self.edges.tolist())}
            self._rows_for = self.edges
        return self._rows

    def element_at(self, pp):
        """``(kind, index)`` of the cage element a Coin picked point hit, or None."""
        from pivy import coin
        path, detail = pp.getPath(), pp.getDetail()
        if detail is None or not path.containsNode(self.root):
            return None
        if path.containsNode(self.points) and detail.isOfType(
                coin.SoPointDetail.getClassTypeId()):
            return "Vertex", coin.cast(detail, "SoPointDetail").getCoordinateIndex()
        if path.containsNode(self.lines) and detail.isOfType(coin.SoLineDetail.getClassTypeId()):
            return "Edge", coin.cast(detail, "SoLineDetail").getLineIndex()
        if path.containsNode(self.faces) and detail.isOfType(coin.SoFaceDetail.getClassTypeId()):
            return "Face", coin.cast(detail, "SoFaceDetail").getFaceIndex()
        return None


class MoveDragger:
    """A Coin dragger at a point (free, along an axis or in a plane, see :data:`MODES`).

    No pivy dragger callbacks are used: pivy calls them without taking Python's GIL (FreeCAD
    keeps it released in its event loop), which crashes. The editor reads the dragger between
    a press and a release instead (:meth:`CageEditor._pressed`)."""

    def __init__(self):
        from pivy import coin
        self.root = coin.SoSwitch()
        self.sep = coin.SoSeparator()
        self.transform = coin.SoTransform()
        self.sep.addChild(self.transform)
        self.root.addChild(self.sep)
        # one dragger of each kind, made once and never removed: Coin (the event grabber,
        # FreeCAD's highlight paths) may still point at a dragger that was dropped
        self.choice = coin.SoSwitch()
        self.kinds = {"free": coin.SoDragPointDragger(), "1d": coin.SoTranslate1Dragger(),
                      "2d": coin.SoTranslate2Dragger()}
        for d in self.kinds.values():
            self.choice.addChild(d)
        # the free dragger is a composite: its line and plane draggers take the press, its own
        # isActive stays False while one of them is held
        self.parts = {"free": [self.kinds["free"].getPart(f"{axes}Translator", False)
                               for axes in ("x", "y", "z", "xy", "xz", "yz")],
                      "1d": [], "2d": []}
        self.parts["free"] = [p for p in self.parts["free"] if p is not None]
        self.sep.addChild(self.choice)
        self.dragger = None
        self.mode = self.kind = None
        self.size = 1.0
        self.dragging = False
        self.root.whichChild = -1

    def place(self, centre, size, mode="free"):
        """Show the dragger at ``centre`` with ``size``; ``mode`` in :data:`MODES`."""
        from pivy import coin
        if mode not in MODES:
            raise ValueError(f"unknown dragger mode {mode!r}; use one of {MODES}")
        kind = "free" if mode == "free" else ("1d" if len(mode) == 1 else "2d")
        self.dragger, self.mode, self.kind = self.kinds[kind], mode, kind
        self.choice.whichChild = list(self.kinds).index(kind)
        # the dragger moves along its local x (1D) or in its local xy plane (2D)
        rot = {"free": coin.SbRotation(), "x": coin.SbRotation(),
               "y": coin.SbRotation(coin.SbVec3f(1, 0, 0), coin.SbVec3f(0, 1, 0)),
               "z": coin.SbRotation(coin.SbVec3f(1, 0, 0), coin.SbVec3f(0, 0, 1)),
               "xy": coin.SbRotation(),
               "yz": coin.SbRotation(coin.SbVec3f(0, 0, 1), coin.SbVec3f(1, 0, 0)),
               "zx": coin.SbRotation(coin.SbVec3f(0, 0, 1), coin.SbVec3f(0, 1, 0))}[mode]
        self.size = float(size)
        self.transform.translation.setValue(*[float(c) for c in centre])
        self.transform.rotation.setValue(rot)
        self.transform.scaleFactor.setValue(self.size, self.size, self.size)
        self.dragger.translation.setValue(0, 0, 0)
        self.root.whichChild = 0

    def hide(self):
        self.root.whichChild = -1

    def visible(self):
        return self.root.whichChild.getValue() == 0

    def active(self):
        """Whether the user holds the dragger (Coin's ``isActive``)."""
        if self.dragger is None or not self.visible():
            return False
        return bool(self.dragger.isActive.getValue()) or any(
            bool(p.isActive.getValue()) for p in self.parts[self.kind])

    def delta(self):
        """The displacement the dragger shows, in the surface's local coordinates."""
        from pivy import coin
        t = self.dragger.translation.getValue()
        v = self.transform.rotation.getValue().multVec(coin.SbVec3f(t[0], t[1], t[2]))
        return np.array(v.getValue(), dtype=float) * self.size


class CageEditor:
    """Edit mode of one surface: overlay, selection sync, dragger and live drag.

    Made by the view provider's ``setEdit``; ``close()`` undoes everything it added to the scene.
    ``panel`` (optional) is told ``on_selection()`` / ``on_document()``.
    """

    def __init__(self, vobj):
        from pivy import coin

        from .view_surface import COLOURS as EDGE_COLOURS, edge_kinds
        self._edge_colour = lambda obj, edges: [EDGE_COLOURS[k] for k in edge_kinds(obj, edges)]
        self.vobj = vobj
        self.obj = vobj.Object
        self.panel = None
        self.mode = "free"
        self.overlay = CageOverlay()
        self.dragger = MoveDragger()
        self.unpickable = coin.SoPickStyle()
        self.unpickable.style = coin.SoPickStyle.UNPICKABLE
        self.scene = coin.SoSeparator()
        pickable = coin.SoPickStyle()                # the surface's UNPICKABLE stops here
        pickable.style = coin.SoPickStyle.SHAPE
        on_top = coin.SoAnnotation()                 # the dragger over the cage and surface
        on_top.addChild(self.dragger.root)
        for node in (pickable, self.overlay.root, on_top):
            self.scene.addChild(node)
        root = vobj.RootNode
        root.insertChild(self.unpickable, 0)       # the limit surface does not steal the pick
        root.addChild(self.scene)
        self.elements = {k: [] for k in KINDS}
        self.movable = self.obj.Source is None    # a Source-linked cage: detach first
        self._pending = set()
        self.closed = False
        self.preview = None
        self.drags = 0
        self.live_updates = 0
        self._redirect = None                     # the viewer's redirect before a dragger press
        self._release_pending = False
        self._press_moved = False
        self.rebuild()
        import FreeCADGui
        FreeCADGui.Selection.addObserver(self)
        self.view = FreeCADGui.ActiveDocument.ActiveView
        from PySide import QtCore
        self._timer = QtCore.QTimer()
        self._timer.setInterval(POLL_MS)
        self._timer.timeout.connect(self._poll_drag)
        self._watch = _mouse_watch(self)
        self._gl = self.view.graphicsView().viewport()
        self._gl.installEventFilter(self._watch)
        self.sync_selection()

    # ---- scene -------------------------------------------------------------------------------
    def rebuild(self):
        from .view_surface import stored_edges
        self.overlay.rebuild(self.obj, self._edge_colour(self.obj, stored_edges(self.obj)))

    def close(self):
        import FreeCADGui
        self.closed = True
        self.end_box()
        self._timer.stop()
        self._restore_redirect()
        try:
            self._gl.removeEventFilter(self._watch)
        except RuntimeError:              # the view was closed first
            pass
        try:
            FreeCADGui.Selection.removeObserver(self)
        except Exception:
            pass
        root = self.vobj.RootNode
        for node in (self.scene, self.unpickable):
            if root.findChild(node) >= 0:
                root.removeChild(node)

    def on_document(self, prop):
        """A property of the surface changed (an edit, an undo): redraw, tell the panel."""
        if self.dragger.dragging:
            return
        if prop in ("CagePoints", "CageFaceSizes", "CageFaceIndices", "Sharpness",
                    "KnotSpacings", "HoleFaces", "CornerSharpness", "Scheme", "Source"):
            # an undo or an edit sets several properties one by one: redraw once, after them
            if not self._pending:
                from PySide import QtCore
                QtCore.QTimer.singleShot(0, self._document_changed)
            self._pending.add(prop)

    def _document_changed(self):
        props, self._pending = self._pending, set()
        if self.closed:
            return
        self.movable = self.obj.Source is None
        self.rebuild()
        self.sync_selection()
        if self.panel is not None:
            self.panel.on_document(",".join(sorted(props)))

    def flush(self):
        """Apply pending document changes now (tests, and before reading the panel)."""
        if self._pending:
            self._document_changed()

    def element_picked(self, pp):
        """The sub-element name of a pick on the overlay, or None (see :func:`pick_element`)."""
        return pick_element(self.vobj, self.overlay, pp)

    # ---- selection (FreeCAD's; the overlay shows it) ----------------------------------------
    def sync_selection(self):
        if self.closed:
            return
        if self._pending:                     # the cage is being changed: redrawn after
            return
        self.elements = selected_elements(self.obj, drop_stale=True)
        self.overlay.selected = {k: set(v) for k, v in self.elements.items()}
        self.overlay.recolour()
        self.place_dragger()
        if self.panel is not None:
            self.panel.on_selection()

    def vertices(self):
        return element_vertices(self.obj, self.elements)

    def centroid(self):
        ids = self.vertices()
        return cage_points(self.obj)[ids].mean(axis=0) if ids else None

    def place_dragger(self):
        if self.dragger.dragging:
            return
        c = self.centroid()
        if c is None or not self.movable:        # nothing selected, or a Source-linked cage
            self.dragger.hide()
            return
        pts = cage_points(self.obj)
        diag = float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0))) or 1.0
        self.dragger.place(c, DRAGGER_SIZE * diag, self.mode)

    def set_mode(self, mode):
        self.mode = mode
        self.place_dragger()

    # selection observer (FreeCADGui.Selection.addObserver)
    def _ours(self, doc, obj):
        return doc == self.obj.Document.Name and obj == self.obj.Name

    def addSelection(self, doc, obj, sub, pnt):
        if self._ours(doc, obj) and not getattr(self, "_bulk", False):
            self.sync_selection()

    def removeSelection(self, doc, obj, sub):
        if self._ours(doc, obj):
            self.sync_selection()

    def setSelection(self, doc):
        self.sync_selection()

    def clearSelection(self, doc):
        self.sync_selection()

    def setPreselection(self, doc, obj, sub):
        parsed = parse_element(sub) if self._ours(doc, obj) else None
        self.overlay.preselected = parsed
        self.overlay.recolour()

    def removePreselection(self, doc, obj, sub):
        if self.overlay.preselected is not None:
            self.overlay.preselected = None
            self.overlay.recolour()

    # ---- box and lasso selection ------------------------------------------------------------
    def start_box(self, kind="Vertex", done=None, lasso=False):
        """The next left-button drag in the 3D view selects the ``kind`` elements inside the
        rectangle (``lasso``: inside the path the mouse draws), all their vertices inside; with
        Ctrl they are added to the selection."""
        import FreeCADGui
        from pivy import coin
        self.end_box()
        view = FreeCADGui.ActiveDocument.ActiveView
        self._box = {"view": view, "kind": kind, "done": done, "start": None, "band": None,
                     "lasso": bool(lasso), "path": []}
        self._box["cbs"] = [
            (coin.SoMouseButtonEvent.getClassTypeId(),
             view.addEventCallbackPivy(coin.SoMouseButtonEvent.getClassTypeId(),
                                       self._box_button)),
            (coin.SoLocation2Event.getClassTypeId(),
             view.addEventCallbackPivy(coin.SoLocation2Event.getClassTypeId(),
                                       self._box_move))]

    def end_box(self):
        box = getattr(self, "_box", None)
        if box is None:
            return
        self._box = None
        for kind, cb in box["cbs"]:
            try:
                box["view"].removeEventCallbackPivy(kind, cb)
            except Exception:
                pass
        if box["band"] is not None:
            box["band"].hide()
            box["band"].deleteLater()
        if box["done"] is not None:
            box["done"]()

    def _gl_widget(self, view):
        return view.graphicsView().viewport()

    def _qt_point(self, view, pos):
        """Coin pixel position (device pixels, y up) -> Qt widget position (y down)."""
        w = self._gl_widget(view)
        size = view.getSize()
        sx, sy = w.width() / float(size[0]), w.height() / float(size[1])
        return int(round(pos[0] * sx)), int(round((size[1] - 1 - pos[1]) * sy))

    def _box_button(self, ecb):
        from pivy import coin
        box = getattr(self, "_box", None)
        ev = ecb.getEvent()
        if box is None or ev.getButton() != coin.SoMouseButtonEvent.BUTTON1:
            return
        pos = tuple(ev.getPosition().getValue())
        ecb.setHandled()
        if ev.getState() == coin.SoButtonEvent.DOWN:
            from PySide import QtGui
            box["start"] = pos
            box["path"] = [pos]
            parent = self._gl_widget(box["view"])
            band = _LassoBand(parent) if box["lasso"] else \
                QtGui.QRubberBand(QtGui.QRubberBand.Rectangle, parent)
            box["band"] = band
            self._box_show(pos)
            band.show()
        elif ev.getState() == coin.SoButtonEvent.UP and box["start"] is not None:
            add = bool(ev.wasCtrlDown())
            if box["lasso"]:
                self.lasso_select(box["kind"], box["path"] + [pos], add)
            else:
                self.box_select(box["kind"], box["start"], pos, add)
            self.end_box()

    def _box_move(self, ecb):
        box = getattr(self, "_box", None)
        if box is None or box["start"] is None:
            return
        ecb.setHandled()
        pos = tuple(ecb.getEvent().getPosition().getValue())
        box["path"].append(pos)
        self._box_show(pos)

    def _box_show(self, pos):
        from PySide import QtCore
        box = self._box
        view = box["view"]
        if box["lasso"]:
            box["band"].set_path([self._qt_point(view, p) for p in box["path"]])
            return
        a = self._qt_point(view, box["start"])
        b = self._qt_point(view, pos)
        box["band"].setGeometry(QtCore.QRect(QtCore.QPoint(*a), QtCore.QPoint(*b)).normalized())

    def _screen_points(self):
        import FreeCAD
        import FreeCADGui
        view = FreeCADGui.ActiveDocument.ActiveView
        place = self.obj.Placement
        return np.array([view.getPointOnScreen(place.multVec(FreeCAD.Vector(*p)))
                         for p in cage_points(self.obj).tolist()], dtype=float).reshape(-1, 2)

    def box_select(self, kind, a, b, add=False):
        """Select the ``kind`` elements whose vertices all lie in the screen rectangle ``a``-``b``
        (Coin pixel positions, as ``view.getPointOnScreen`` gives)."""
        scr = self._screen_points()
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        return self._select_inside(kind, ((scr >= lo) & (scr <= hi)).all(axis=1), add)

    def lasso_select(self, kind, path, add=False):
        """Select the ``kind`` elements whose vertices all lie inside the closed screen path."""
        return self._select_inside(kind, inside_polygon(self._screen_points(), path), add)

    def _select_inside(self, kind, inside, add):
        import FreeCADGui
        from .view_surface import stored_edges
        if kind == "Vertex":
            ids = np.flatnonzero(inside).tolist()
        elif kind == "Edge":
            ids = np.flatnonzero(inside[stored_edges(self.obj)].all(axis=1)).tolist()
        else:
            ids = [k for k, f in enumerate(cage_faces(self.obj)) if inside[f].all()]
        doc, name = self.obj.Document.Name, self.obj.Name
        if not add:
            FreeCADGui.Selection.clearSelection()
        self._bulk = True
        try:
            for k in ids:
                FreeCADGui.Selection.addSelection(doc, name, element_name(kind, k))
        finally:
            self._bulk = False
        self.sync_selection()
        return ids

    # ---- live drag ---------------------------------------------------------------------------
    def _pressed(self, pos):
        """Left button down in the view (``pos``: Qt widget position), seen before FreeCAD's
        viewer translates it. A press on the dragger goes straight to the scene graph until the
        release (the viewer's redirect): FreeCAD's navigation styles hold back a left press that
        comes within the double-click interval (400 ms) of the previous one and hand it on only
        at the release, so a vertex clicked and its dragger grabbed at once (a fast user) gave a
        dragger that never moved and then kept every later event (it had its press, at the
        release, and no release); a click on the dragger also cleared the selection, as the
        navigation style does for a click that nothing took. Coin then sends the dragger every
        event until the release, so the drag is followed by reading the dragger from a timer
        between the press and the release."""
        self._restore_redirect()
        if self.dragger.visible() and not self.closed and self._on_dragger(pos):
            viewer = self.view.getViewer()
            self._redirect = bool(viewer.isRedirectedToSceneGraph())
            viewer.setRedirectToSceneGraph(True)
            self._press_moved = False
        self._last = None
        self._timer.start()

    def _on_dragger(self, pos):
        """Whether a press at the Qt widget position ``pos`` picks the dragger: the nearest hit
        of a ray pick at the viewer's pick radius, as Coin's event handling picks."""
        from pivy import coin
        try:
            viewer = self.view.getViewer()
            render = viewer.getSoRenderManager()
            region = render.getViewportRegion()
            size = region.getWindowSize()
            w = self._gl
            sx, sy = size[0] / float(max(w.width(), 1)), size[1] / float(max(w.height(), 1))
            at = coin.SbVec2s(int(pos.x() * sx), int((w.height() - pos.y() - 1) * sy))
            pick = coin.SoRayPickAction(region)
            pick.setPoint(at)
            pick.setRadius(float(viewer.getPickRadius()))
            pick.apply(render.getSceneGraph())
            pp = pick.getPickedPoint()
            return pp is not None and pp.getPath().containsNode(self.dragger.root)
        except Exception as exc:          # no pick: leave the press to the navigation style
            import FreeCAD
            FreeCAD.Console.PrintWarning(f"SubdivWorkbench: dragger pick failed: {exc}\n")
            return False

    def _restore_redirect(self):
        self._release_pending = False
        if self._redirect is None:
            return
        was, self._redirect = self._redirect, None
        try:
            self.view.getViewer().setRedirectToSceneGraph(was)
        except Exception:                 # the view was closed
            pass

    def _dragger_clicked(self):
        """The left button released on the dragger with no move since the press. A Coin
        dragger grabs the events only from its first move on and does not take a release
        without one, so this release would go through the whole scene: FreeCAD's selection
        node would take it as a click on what lies behind the dragger, and the dragger would
        stay active, following the mouse with no button held. It goes to the dragger alone
        instead; the selection stays (what a Blender or Rhino user expects of a click on the
        gizmo)."""
        from pivy import coin
        d = self.dragger.dragger
        try:
            ev = coin.SoMouseButtonEvent()
            ev.setButton(coin.SoMouseButtonEvent.BUTTON1)
            ev.setState(coin.SoButtonEvent.UP)
            ev.setTime(coin.SbTime.getTimeOfDay())
            action = coin.SoHandleEventAction(
                self.view.getViewer().getSoRenderManager().getViewportRegion())
            action.setEvent(ev)
            action.apply(d)
        finally:
            for node in [d] + self.dragger.parts[self.dragger.kind]:
                if node.isActive.getValue():
                    node.isActive = False
        self._released()

    def _released(self):
        """Left button up, before the viewer has it: the dragger still holds every move it got,
        so it is read now too (a drag quicker than POLL_MS is then not lost), and once more
        after Coin took the release."""
        from PySide import QtCore
        self._poll_drag()
        self._release_pending = True
        QtCore.QTimer.singleShot(0, self._after_release)   # after Coin handled the release

    def _after_release(self):
        self._restore_redirect()
        self._timer.stop()
        self._poll_drag()

    def _poll_drag(self):
        d = self.dragger
        if d.active():
            if not d.dragging:
                d.dragging = True
                self._drag_start()
            delta = d.delta()
            if self._last is None or not np.array_equal(delta, self._last):
                self._last = delta
                self._drag_motion(delta)
        elif d.dragging:
            self._drag_finish()

    def _drag_start(self):
        from ..app.live import DragMesh, LivePreview
        self.drag_ids = self.vertices()
        self.drag_base = cage_points(self.obj)
        self.drag_mesh = self.obj.Mesh.copy()
        try:
            self.preview = DragMesh(LivePreview(self.obj), self.drag_base, self.drag_ids,
                                    self.obj.Placement)
        except Exception as exc:           # a broken cage: drag the overlay only
            import FreeCAD
            FreeCAD.Console.PrintWarning(f"SubdivWorkbench: no live preview: {exc}\n")
            self.preview = None

    def _moved(self, delta):
        pts = self.drag_base.copy()
        pts[self.drag_ids] += delta
        return pts

    def _drag_motion(self, delta):
        pts = self._moved(delta)
        self.overlay.set_points(pts)
        if self.preview is not None:
            # no transaction is open: not an undo step
            self.obj.Mesh = self.preview.mesh(delta)
            self.live_updates += 1

    def _drag_finish(self):
        d = self.dragger
        if not d.dragging:
            return
        delta = d.delta()
        d.dragging = False
        self.obj.Mesh = self.drag_mesh    # the undo step records the mesh from before the drag
        self.preview = None
        if np.linalg.norm(delta) > 0 and self.drag_ids:
            self.drags += 1
            from . import cage_editor_panel
            cage_editor_panel.run_op(self.obj, "Move cage points", "move_cage_points",
                                     self.obj, self.drag_ids, delta=tuple(map(float, delta)))
        else:
            self.overlay.set_points(self.drag_base)
        self.rebuild()
        self.sync_selection()


def _mouse_watch(editor):
    """A Qt event filter telling ``editor`` of left-button presses and releases in the view
    (before the viewer sees them); an event after a release that the editor has not yet seen
    through hands the view back to the navigation style first."""
    from PySide import QtCore
    press = (QtCore.QEvent.MouseButtonPress, QtCore.QEvent.MouseButtonDblClick)

    class MouseWatch(QtCore.QObject):
        def eventFilter(self, obj, event):      # noqa: N802 - Qt's name
            t = event.type()
            if t in press + (QtCore.QEvent.MouseButtonRelease,) \
                    and event.button() == QtCore.Qt.LeftButton:
                if t in press:
                    editor._pressed(event.pos())
                elif editor._redirect is not None and not editor._press_moved \
                        and editor.dragger.active():
                    editor._dragger_clicked()
                    return True                  # nobody else sees this release
                else:
                    editor._released()
            elif t == QtCore.QEvent.MouseMove:
                if editor._release_pending:
                    editor._restore_redirect()
                elif editor._redirect is not None:
                    editor._press_moved = True   # the dragger has it: it grabs the events
            return False

    return MouseWatch()


def inside_polygon(points, path):
    """Boolean per 2D point: inside the closed polygon ``path`` (even-odd rule, vectorised)."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    poly = np.asarray(path, dtype=float).reshape(-1, 2)
    if len(poly) < 3:
        return np.zeros(len(pts), dtype=bool)
    a, b = poly, np.roll(poly, -1, axis=0)
    x, y = pts[:, :1], pts[:, 1:]
    crosses = (a[:, 1] > y) != (b[:, 1] > y)
    dy = np.where(b[:, 1] == a[:, 1], 1.0, b[:, 1] - a[:, 1])
    at = a[:, 0] + (y - a[:, 1]) * (b[:, 0] - a[:, 0]) / dy
    return (crosses & (x < at)).sum(axis=1) % 2 == 1


def _LassoBand(parent):                 # noqa: N802 - a widget class made on first use (Qt)
    from PySide import QtCore, QtGui

    class LassoBand(QtGui.QWidget):
        """The lasso's path drawn over the 3D view."""

        def __init__(self, parent):
            super().__init__(parent)
            self.setAttribute(QtCore.Qt.WA_TransparentForMouseEvents)
            self.setAttribute(QtCore.Qt.WA_NoSystemBackground)
            self.setGeometry(parent.rect())
            self.path = []

        def set_path(self, path):
            self.path = path
            self.update()

        def paintEvent(self, event):      # noqa: N802 - Qt's name
            if len(self.path) < 2:
                return
            p = QtGui.QPainter(self)
            p.setPen(QtGui.QPen(QtGui.QColor(255, 140, 0), 2))
            p.setBrush(QtGui.QColor(255, 140, 0, 40))
            p.drawPolygon(QtGui.QPolygon([QtCore.QPoint(*q) for q in self.path]))
            p.end()

    return LassoBand(parent)


def pick_element(vobj, overlay, pp):
    """``Vertex<k>``/``Edge<k>``/``Face<k>`` for a picked point on the overlay (None if not
    on it). A pick on a face or edge near one of its vertices (or a face near one of its edges,
    within the view's pick radius) gives the vertex (edge): what lies on top wins."""
    hit = overlay.element_at(pp)
    if hit is None:
        return None
    kind, index = hit
    if kind != "Vertex":
        try:
            kind, index = _prefer_lower(vobj, overlay, kind, index, pp)
        except Exception:               # no active 3D view (tests, scripts): keep the hit
            pass
    return element_name(kind, index)


def _prefer_lower(vobj, overlay, kind, index, pp):
    import FreeCADGui
    view = FreeCADGui.ActiveDocument.ActiveView
    radius = 6.0
    try:
        radius = float(view.getViewer().getPickRadius())
    except Exception:
        pass
    place = vobj.Object.Placement
    p = pp.getPoint().getValue()
    import FreeCAD
    at = np.array(view.getPointOnScreen(FreeCAD.Vector(*p)), dtype=float)
    pts = overlay.pts                  # FreeCAD asks for every point along the ray: no re-reads
    if kind == "Edge":
        verts = overlay.edges[index].tolist()
        edges = []
    else:
        face = overlay.face_list[index]
        verts = face
        edges = [tuple(sorted((a, b))) for a, b in zip(face, face[1:] + face[:1])]

    def screen(i):
        return np.array(view.getPointOnScreen(place.multVec(FreeCAD.Vector(*pts[i]))), float)

    scr = {i: screen(i) for i in verts}
    near = [(np.linalg.norm(scr[i] - at), i) for i in verts]
    best = min(near)
    if best[0] <= radius:
        return "Vertex", best[1]
    if edges:
        rows = overlay.edge_rows()
        dist = []
        for a, b in edges:
            u, v = scr[a], scr[b]
            d = v - u
            t = np.clip(np.dot(at - u, d) / max(np.dot(d, d), 1e-12), 0, 1)
            dist.append((np.linalg.norm(u + t * d - at), rows.get((a, b))))
        best = min(dist, key=lambda x: x[0])
        if best[0] <= radius and best[1] is not None:
            return "Edge", best[1]
    return kind, index
