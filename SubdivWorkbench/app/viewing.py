"""View providers attached from the App layer, headless-safe; sources hidden only after success.

The features are made and restored in documents that may have been written headless (no saved view
provider): :func:`attach` gives an object its Python view provider when the GUI is up, at once for
a new object and deferred after a restore (the GUI document is restored after the objects, and a
proxy set meanwhile hides the object). :func:`hide_source_after_success` marks a source to be hidden
by the first successful recompute of the object made on it, so a failed feature never leaves the
view empty.
"""

import importlib

from . import compat

#: feature type -> (module under SubdivWorkbench.gui, view provider class)
VIEW_PROVIDERS = {
    "SubdivSurface": ("view_surface", "ViewProviderSubdivSurface"),
    "SubdivShape": ("view_shape", "ViewProviderSubdivShape"),
    "SubdivCurve": ("view_curve", "ViewProviderSubdivCurve"),
}


def _class(type_name):
    module, name = VIEW_PROVIDERS[type_name]
    return getattr(importlib.import_module(f"SubdivWorkbench.gui.{module}"), name)


def attach(obj, type_name, deferred=False):
    """Give ``obj`` its view provider (no-op headless). ``deferred``: after the current restore."""
    if not compat.gui_up():
        return
    if deferred:
        from PySide import QtCore
        QtCore.QTimer.singleShot(0, lambda: _attach_now(obj, type_name))
    else:
        _attach_now(obj, type_name)


def _attach_now(obj, type_name):
    try:
        vobj = obj.ViewObject
    except Exception:            # the object was deleted in the meantime
        return
    if vobj is None:
        return
    # giving a view provider is not an edit of the document: "NoModify" while it is set, on every
    # view property: FreeCAD 1.0's Part view provider re-sets some of its own properties (same
    # values) when its Proxy is assigned, which marks a document opened headless modified
    quiet = [name for name in vobj.PropertiesList if not _has_status(vobj, name, "NoModify")]
    for name in quiet:
        _set_status(vobj, name, "NoModify")
    try:
        _give(vobj, type_name)
    finally:
        for name in quiet:
            _set_status(vobj, name, "-NoModify")


def _has_status(vobj, name, status):
    try:
        return status in vobj.getPropertyStatus(name)
    except Exception:
        return False


def _set_status(vobj, name, status):
    try:
        vobj.setPropertyStatus(name, status)
    except Exception:            # a version without the status: the document shows modified
        pass


def set_quietly(vobj, name, value):
    """``vobj.<name> = value`` without marking the document modified (property status
    ``NoModify`` around the assignment): a default given by a view provider, not a user's edit
    (a document made headless gets its view properties when it is opened)."""
    _set_status(vobj, name, "NoModify")
    try:
        setattr(vobj, name, value)
    finally:
        _set_status(vobj, name, "-NoModify")


def _give(vobj, type_name):
    cls = _class(type_name)
    # without a saved view provider 0.20 leaves a placeholder (not None) in Proxy
    if not isinstance(getattr(vobj, "Proxy", None), cls):
        visible = bool(vobj.Visibility)
        cls(vobj)
        if bool(vobj.Visibility) != visible:
            vobj.Visibility = visible
    proxy = getattr(vobj, "Proxy", None)
    if isinstance(proxy, cls) and not hasattr(proxy, "Object"):      # attach() sets Object
        proxy.attach(vobj)                   # 0.20 does not attach a proxy set after restore


def hide_source_after_success(proxy, source):
    """Hide ``source`` in the 3D view at the next successful recompute of ``proxy``'s object."""
    if compat.gui_up() and source is not None and getattr(source, "ViewObject", None) is not None:
        proxy._hide_on_success = source


def succeeded(proxy):
    """Called at the end of a successful ``execute``: hide the pending source, if any."""
    source = getattr(proxy, "_hide_on_success", None)
    if source is None:
        return
    proxy._hide_on_success = None
    try:
        if source.ViewObject is not None:
            source.ViewObject.Visibility = False
    except Exception:            # the source was deleted meanwhile
        pass
