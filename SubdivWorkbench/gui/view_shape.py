"""``ViewProviderSubdivShape``: the B-rep limit surface (a Part view provider with its own icon,
the linked surface nested under it in the tree).

The class and module names are stored in documents: keep
``SubdivWorkbench.gui.view_shape.ViewProviderSubdivShape``. Attached by
:func:`SubdivWorkbench.app.viewing.attach` (also for documents made headless).
"""

from . import icon_path


class _PartViewProvider:
    """What the shape and curve view providers share: Part's display modes, no stored state."""

    icon = "Workbench.svg"
    link = "Source"

    def __init__(self, vobj):
        vobj.Proxy = self

    def attach(self, vobj):
        self.Object = vobj.Object

    def getDefaultDisplayMode(self):
        return "Flat Lines"

    def getIcon(self):
        return icon_path(self.icon)

    def claimChildren(self):
        obj = getattr(self, "Object", None)
        src = getattr(obj, self.link, None) if obj is not None else None
        return [src] if src is not None else []

    def onDelete(self, vobj, subelements):
        """Deleting the result shows its source again."""
        for child in self.claimChildren():
            if getattr(child, "ViewObject", None) is not None:
                child.ViewObject.Visibility = True
        return True

    def dumps(self):
        return None

    def loads(self, state):
        return None

    __getstate__ = dumps
    __setstate__ = loads


class ViewProviderSubdivShape(_PartViewProvider):
    """View provider of :class:`SubdivWorkbench.app.shape.SubdivShape`."""

    icon = "SubdivShape.svg"
    link = "Surface"
