"""``ViewProviderSubdivSurface``: shows the limit Mesh and, on top, the control cage.

The class and module names are stored in documents: keep
``SubdivWorkbench.gui.view_surface.ViewProviderSubdivSurface``.

Cage edges are drawn in colour: creases (infinite sharpness or a zero knot spacing) red,
semi-sharp edges orange, edges with their own knot spacing blue. Picking a cage line in the 3D
view selects the sub-element ``Edge<k>`` (row k-1 of :func:`stored_edges`: numbered from 1, as
FreeCAD 1.0 drops an index 0). Double-click (or *Edit cage*) enters the cage edit mode of
:mod:`.cage_editor`: vertices, edges and faces become pickable (``Vertex<k>``, ``Edge<k>``,
``Face<k>``), with a dragger and the *Edit cage* task panel.
"""

import math

import numpy as np

from ..app import compat, edgedata
from . import icon_path
from .view_polygons import attach_polygon_edges


class _Colours(dict):
    """Edge colours by kind; "plain" and "crease" follow the CageColour / CreaseColour
    preferences (read at each lookup, so a change shows at the next cage update)."""

    PREFERENCES = {"plain": "CageColour", "crease": "CreaseColour"}

    def __getitem__(self, kind):
        if kind in self.PREFERENCES:
            from ..app import preferences
            return preferences.colour(self.PREFERENCES[kind])
        return dict.__getitem__(self, kind)


COLOURS = _Colours({"plain": (0.15, 0.15, 0.2), "crease": (0.9, 0.1, 0.1),
                    "semi": (1.0, 0.55, 0.0), "knot": (0.1, 0.35, 0.95),
                    "picked": (1.0, 0.9, 0.0)})


def stored_edges(obj):
    """(m, 2) int: the undirected edges (i < j) of ``obj``'s stored cage, sorted; no validation."""
    sizes = np.array(obj.CageFaceSizes, dtype=np.int64)
    flat = np.array(obj.CageFaceIndices, dtype=np.int64)
    if len(sizes) == 0 or sizes.sum() != len(flat) or (sizes < 1).any():
        return np.zeros((0, 2), dtype=np.int64)
    start = np.repeat(np.cumsum(sizes) - sizes, sizes)
    pos = np.arange(len(flat)) - start
    nxt = flat[start + (pos + 1) % np.repeat(sizes, sizes)]
    pairs = np.stack([np.minimum(flat, nxt), np.maximum(flat, nxt)], axis=1)
    return np.unique(pairs, axis=0)


def edge_kinds(obj, edges):
    """A colour name per edge from the values the scheme reads (bad values: plain): under the
    NURSS schemes knot spacings ("knot", zero = "crease"), under the others sharpness ("crease",
    "semi"); values the scheme ignores are not coloured (Status notes them)."""
    from ..app.surface import uses_knots, uses_sharpness
    scheme = getattr(obj, "Scheme", "catmull-clark")
    use_knots, use_sharp = uses_knots(scheme), uses_sharpness(scheme)
    sharp, knots = {}, {}
    for name, out in (("Sharpness", sharp), ("KnotSpacings", knots)):
        for k, v in dict(getattr(obj, name)).items():
            try:
                i, j = edgedata.parse_key(k)
                out.setdefault((min(i, j), max(i, j)), []).append(float(v))
            except (ValueError, TypeError):
                continue
    kinds = []
    for i, j in edges.tolist():
        s = max(sharp.get((i, j), [0.0])) if use_sharp else 0.0
        d = knots.get((i, j)) if use_knots else None
        if s >= 10 or math.isinf(s) or (d is not None and min(d) == 0):
            kinds.append("crease")
        elif s > 0:
            kinds.append("semi")
        elif d is not None:
            kinds.append("knot")
        else:
            kinds.append("plain")
    return kinds


class ViewProviderSubdivSurface:
    """View provider of :class:`SubdivWorkbench.app.surface.SubdivSurface`."""

    def __init__(self, vobj):
        vobj.Proxy = self
        self._setup(vobj)

    def _setup(self, vobj):
        """The view properties, added with their defaults where missing (a document made
        headless has none): the defaults are set without marking the document modified."""
        from ..app.viewing import set_quietly
        have = vobj.PropertiesList
        tr = compat.QT_TRANSLATE_NOOP
        for kind, name, tip, default in (
                ("App::PropertyBool", "ShowCage", tr("App::Property", "Show the control cage"),
                 True),
                ("App::PropertyFloat", "CageLineWidth",
                 tr("App::Property", "Line width of the control cage"), 2.0)):
            if name not in have:
                vobj.addProperty(kind, name, "Cage", tip)
                set_quietly(vobj, name, default)

    # ---- scene ----------------------------------------------------------------------------------
    def attach(self, vobj):
        from pivy import coin
        self.Object = vobj.Object
        self.picked = set()
        self._setup(vobj)
        self.switch = coin.SoSwitch()
        sep = coin.SoSeparator()
        self.style = coin.SoDrawStyle()
        self.style.lineWidth = vobj.CageLineWidth
        self.style.pointSize = 5
        self.coords = coin.SoCoordinate3()
        self.material = coin.SoMaterial()
        binding = coin.SoMaterialBinding()
        binding.value = coin.SoMaterialBinding.PER_PART
        self.lines = coin.SoIndexedLineSet()
        light = coin.SoLightModel()
        light.model = coin.SoLightModel.BASE_COLOR
        pick = coin.SoPickStyle()
        pick.style = coin.SoPickStyle.SHAPE
        for node in (light, pick, self.style, self.coords, self.material, binding, self.lines):
            sep.addChild(node)
        self.switch.addChild(sep)
        self._show(vobj)
        vobj.RootNode.addChild(self.switch)
        self.update_cage(vobj.Object)
        self.polygons = attach_polygon_edges(vobj)      # Flat Lines: refined polygons

    def update_cage(self, obj):
        if not hasattr(self, "coords"):
            return
        pts = [tuple(p) for p in obj.CagePoints]
        edges = stored_edges(obj)
        if len(edges) and edges.max() >= len(pts):
            edges = np.zeros((0, 2), dtype=np.int64)
        self.edges = edges
        self.coords.point.setValues(0, len(pts), pts)
        self.coords.point.setNum(len(pts))
        idx = np.concatenate([edges, -np.ones((len(edges), 1), dtype=np.int64)], axis=1).ravel()
        self.lines.coordIndex.setValues(0, len(idx), idx.tolist())
        self.lines.coordIndex.setNum(len(idx))
        kinds = edge_kinds(obj, edges)
        colours = [COLOURS["picked" if k in self.picked else kind] for k, kind in enumerate(kinds)]
        self.material.diffuseColor.setValues(0, len(colours), colours)
        self.material.diffuseColor.setNum(max(len(colours), 1))

    def set_picked(self, edge_ids):
        """Highlight these cage edges (indices into :func:`stored_edges`)."""
        self.picked = set(int(e) for e in edge_ids)
        self.update_cage(self.Object)

    def updateData(self, obj, prop):
        if prop in ("CagePoints", "CageFaceSizes", "CageFaceIndices", "Sharpness",
                    "KnotSpacings", "Scheme"):
            self.update_cage(obj)
        editor = getattr(self, "editor", None)
        if editor is not None:
            editor.on_document(prop)

    def _show(self, vobj):
        editing = getattr(self, "editor", None) is not None
        self.switch.whichChild = 0 if (vobj.ShowCage and vobj.Visibility and not editing) else -1

    def onChanged(self, vobj, prop):
        if prop in ("ShowCage", "Visibility") and hasattr(self, "switch"):
            self._show(vobj)
        elif prop == "CageLineWidth" and hasattr(self, "style"):
            self.style.lineWidth = vobj.CageLineWidth

    def getElementPicked(self, pp):
        """``Vertex<k>`` / ``Edge<k>`` / ``Face<k>`` (from 1) for a click on the cage."""
        from pivy import coin
        editor = getattr(self, "editor", None)
        if editor is not None:
            name = editor.element_picked(pp)
            if name is not None:
                return name
            if pp.getPath().containsNode(editor.scene):
                return None            # the dragger: not a selection
        detail = pp.getDetail()
        if detail is not None and detail.isOfType(coin.SoLineDetail.getClassTypeId()) \
                and pp.getPath().containsNode(self.lines):
            return f"Edge{coin.cast(detail, 'SoLineDetail').getLineIndex() + 1}"
        raise NotImplementedError     # let the mesh view provider handle its facets

    # ---- editing --------------------------------------------------------------------------------
    def getIcon(self):
        return icon_path("SubdivSurface.svg")

    def claimChildren(self):
        src = getattr(self.Object, "Source", None) if hasattr(self, "Object") else None
        return [src] if src is not None else []

    def doubleClicked(self, vobj):
        import FreeCADGui
        FreeCADGui.ActiveDocument.setEdit(vobj.Object.Name, 0)
        return True

    def setupContextMenu(self, vobj, menu):
        from PySide import QtGui
        action = QtGui.QAction(compat.translate("SubdivWorkbench", "Edit cage"), menu)
        action.triggered.connect(lambda: self.doubleClicked(vobj))
        menu.addAction(action)

    def setEdit(self, vobj, mode=0):
        if mode != 0:
            return None
        import FreeCADGui
        from .cage_editor import CageEditor
        from .cage_editor_panel import CageEditPanel
        if getattr(self, "editor", None) is not None:
            self.editor.close()
        self.editor = CageEditor(vobj)
        if hasattr(self, "switch"):
            self._show(vobj)
        panel = CageEditPanel(vobj.Object, self.editor)
        self.editor.panel = panel
        FreeCADGui.Control.showDialog(panel)
        return True

    def unsetEdit(self, vobj, mode=0):
        if mode != 0:
            return None
        import FreeCADGui
        editor = getattr(self, "editor", None)
        self.editor = None
        if editor is not None:
            editor.close()
        if hasattr(self, "switch"):
            self._show(vobj)
        FreeCADGui.Control.closeDialog()
        return True

    # ---- state: nothing to store ----------------------------------------------------------------
    def dumps(self):
        return None

    def loads(self, state):
        return None

    __getstate__ = dumps
    __setstate__ = loads
