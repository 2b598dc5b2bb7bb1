"""*Flat Lines* of a subdivision surface drawn as its refined polygons (quads for Catmull-Clark,
the n-gons of Doo-Sabin), not the triangles the Mesh is split into.

The Mesh view provider's *Flat Lines* mode is a group of a wire part (draw style, light model,
colour, the mesh shape), a polygon offset and the shaded faces; :func:`attach_polygon_edges`
(called from the surface view provider's ``attach``) puts a switch in place of the wire part:
child 0 is the original triangle wireframe, child 1 the refined polygon edges (an
``SoIndexedLineSet`` sharing the wire part's line style and colour, so ``LineColor`` and
``LineWidth`` still apply). A document observer updates the lines when the surface's Mesh
changes; a document just opened shows the triangles until its next recompute (nothing is
computed on opening). Where the group is not found (another FreeCAD layout), the triangles stay.
"""

import numpy as np

#: (document name, object name) -> PolygonEdges
_NODES = {}
_OBSERVER = None


def polygon_edges(offsets, indices, keep=None):
    """(m, 2) unique undirected edges (i < j) of the polygons ``keep`` selects (all: None)."""
    offsets = np.asarray(offsets, dtype=np.int64)
    indices = np.asarray(indices, dtype=np.int64)
    sizes = np.diff(offsets)
    if keep is not None:
        keep = np.repeat(np.asarray(keep, dtype=bool), sizes)
    start = np.repeat(offsets[:-1], sizes)
    pos = np.arange(len(indices)) - start
    nxt = indices[start + (pos + 1) % np.repeat(sizes, sizes)]
    pairs = np.stack([np.minimum(indices, nxt), np.maximum(indices, nxt)], axis=1)
    if keep is not None:
        pairs = pairs[keep]
    return np.unique(pairs, axis=0) if len(pairs) else np.zeros((0, 2), dtype=np.int64)


def _flat_lines_group(root):
    """``(group, k)``: the Mesh view provider's *Flat Lines* group under ``root`` (the display
    mode group with a polygon offset) and the index of its wire part (a group with a draw style
    and the mesh shape last), or None."""
    from pivy import coin

    def is_type(node, cls):
        return node.isOfType(getattr(coin, cls).getClassTypeId())
    for k in range(root.getNumChildren()):
        switch = root.getChild(k)
        if not is_type(switch, "SoSwitch"):
            continue
        for m in range(switch.getNumChildren()):
            group = switch.getChild(m)
            if not is_type(group, "SoGroup"):
                continue
            kids = [group.getChild(i) for i in range(group.getNumChildren())]
            if not any(is_type(n, "SoPolygonOffset") for n in kids):
                continue
            for i, wire in enumerate(kids):
                if is_type(wire, "SoGroup") and wire.getNumChildren() >= 2 and \
                        is_type(wire.getChild(0), "SoDrawStyle"):
                    return group, i
    return None


class PolygonEdges:
    """The polygon lines of one surface; :meth:`install` puts them into the *Flat Lines* group
    (Python's ``attach`` runs before the Mesh view provider has made its display modes, so
    installing waits for the event loop)."""

    def __init__(self, vobj):
        from pivy import coin
        self.obj = vobj.Object
        self.root = vobj.RootNode
        self.switch = coin.SoSwitch()
        self.coords = coin.SoCoordinate3()
        self.lines = coin.SoIndexedLineSet()
        self.installed = False
        self.tries = 0

    def install(self):
        from pivy import coin
        if self.installed:
            return True
        found = _flat_lines_group(self.root)
        if found is None:
            self.tries += 1
            if self.tries <= 3:
                from PySide import QtCore
                QtCore.QTimer.singleShot(0, self.install)
            return False
        group, index = found
        wire = group.getChild(index)
        self.switch.addChild(wire)                       # 0: the triangles (until computed)
        lines = coin.SoSeparator()
        for k in range(wire.getNumChildren() - 1):        # style, light, binding, colour
            lines.addChild(wire.getChild(k))
        pick = coin.SoPickStyle()
        pick.style = coin.SoPickStyle.UNPICKABLE          # picks go to the faces and the cage
        for node in (pick, self.coords, self.lines):
            lines.addChild(node)
        self.switch.addChild(lines)                      # 1: the refined polygons
        self.switch.whichChild = 0
        group.replaceChild(index, self.switch)
        self.installed = True
        self.update()
        return True

    def update(self):
        if not self.installed:
            return
        proxy = getattr(self.obj, "Proxy", None)
        plan = getattr(proxy, "_plan", None)
        pos = getattr(proxy, "_positions", None)
        if plan is None or pos is None or len(pos) != plan.result.n_vertices:
            self.switch.whichChild = 0
            return
        from ..core.schemes._sharp import visible_faces
        result = plan.result
        edges = polygon_edges(result.face_offsets, result.face_indices, visible_faces(result))
        pts = np.asarray(pos, dtype=float)
        self.coords.point.setValues(0, len(pts), pts.tolist())
        self.coords.point.setNum(len(pts))
        idx = np.concatenate([edges, -np.ones((len(edges), 1), dtype=np.int64)], axis=1).ravel()
        self.lines.coordIndex.setValues(0, len(idx), idx.tolist())
        self.lines.coordIndex.setNum(len(idx))
        self.switch.whichChild = 1


class _Observer:
    """One document observer for all surfaces: a new Mesh redraws that surface's polygons."""

    def slotChangedObject(self, obj, prop):      # noqa: N802 - FreeCAD's names
        if prop == "Mesh":
            node = _NODES.get(_key(obj))
            if node is not None:
                node.update()

    def slotDeletedObject(self, obj):            # noqa: N802
        _NODES.pop(_key(obj), None)

    def slotDeletedDocument(self, doc):          # noqa: N802
        for key in [k for k in _NODES if k[0] == doc.Name]:
            del _NODES[key]


def _key(obj):
    try:
        return obj.Document.Name, obj.Name
    except Exception:
        return None


def attach_polygon_edges(vobj):
    """Draw *Flat Lines* of ``vobj``'s surface as refined polygons (see the module docstring)."""
    global _OBSERVER
    try:
        node = PolygonEdges(vobj)
        node.install()
    except Exception as exc:         # the picture must never break the view provider
        import FreeCAD
        FreeCAD.Console.PrintLog(f"SubdivWorkbench: flat lines stay triangles: {exc}\n")
        return None
    if _OBSERVER is None:
        import FreeCAD
        _OBSERVER = _Observer()
        FreeCAD.addDocumentObserver(_OBSERVER)
    _NODES[_key(vobj.Object)] = node
    return node
