"""``ViewProviderSubdivCurve``: the subdivision curve (a Part view provider with its own icon, the
source wire nested under it in the tree).

The class and module names are stored in documents: keep
``SubdivWorkbench.gui.view_curve.ViewProviderSubdivCurve``. Attached by
:func:`SubdivWorkbench.app.viewing.attach` (also for documents made headless).
"""

from .view_shape import _PartViewProvider


class ViewProviderSubdivCurve(_PartViewProvider):
    """View provider of :class:`SubdivWorkbench.app.curve.SubdivCurve`."""

    icon = "SubdivCurve.svg"
    link = "Source"
