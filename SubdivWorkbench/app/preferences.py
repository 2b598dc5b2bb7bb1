"""The workbench's user preferences: names, types and defaults in one place.

They live in FreeCAD's parameter tree under :data:`PATH` (Edit -> Preferences -> Subdivision edits
them, see :mod:`SubdivWorkbench.gui.preferences_page`). Code reads them through :func:`get` (or the
named helpers) at the moment it needs them, so a change applies at the next recompute or command,
without a restart. Headless (``freecadcmd``, plain Python) the same parameters are read, so a
user's limits hold in macros too; the macro API's own keyword defaults (scheme, levels) stay
explicit and do not follow the GUI defaults.

The cage-edit mode reads ``PreviewLevel`` (levels shown while dragging cage points).
"""

import FreeCAD

from .compat import QT_TRANSLATE_NOOP as _T

PATH = "User parameter:BaseApp/Preferences/Mod/SubdivWorkbench"

#: name: (parameter type, default, tooltip). Colours are packed 0xRRGGBBAA (as FreeCAD stores
#: colours, e.g. by Gui::PrefColorButton).
DEFAULTS = {
    "OutputPointLimit": ("Int", 6_000_000, _T(
        "SubdivWorkbench", "Largest output of a surface recompute (points)")),
    "MaxLevels": ("Int", 12, _T("SubdivWorkbench", "Highest subdivision level a surface accepts")),
    "PreviewLevel": ("Int", 2, _T(
        "SubdivWorkbench", "Subdivision level shown while editing the cage live")),
    "DefaultScheme": ("String", "catmull-clark", _T(
        "SubdivWorkbench", "Scheme of new surfaces made in the GUI")),
    "DefaultLevels": ("Int", 3, _T("SubdivWorkbench", "Levels of new surfaces made in the GUI")),
    "DefaultBoundary": ("String", "edge-only", _T(
        "SubdivWorkbench", "Boundary mode of new surfaces made in the GUI")),
    "BrepDepth": ("Int", 6, _T("SubdivWorkbench", "Largest corner-cell depth of new B-rep shapes "
                               "(the tolerance picks the smallest depth that meets it)")),
    "CageColour": ("Unsigned", 0x262633FF, _T("SubdivWorkbench", "Colour of plain cage edges")),
    "CreaseColour": ("Unsigned", 0xE61A1AFF, _T("SubdivWorkbench", "Colour of crease cage edges")),
    "ProgressPoints": ("Int", 200_000, _T(
        "SubdivWorkbench", "Show a progress dialog above this many output points")),
    "DebugTracebacks": ("Bool", False, _T(
        "SubdivWorkbench", "Print the full Python traceback of a failed recompute")),
}

#: bounds of the integer preferences (the page's spin boxes use them; reads are clamped)
RANGES = {"OutputPointLimit": (1_000, 100_000_000), "MaxLevels": (1, 16), "PreviewLevel": (0, 6),
          "DefaultLevels": (0, 16), "BrepDepth": (1, 6), "ProgressPoints": (0, 100_000_000)}


def group():
    return FreeCAD.ParamGet(PATH)


def get(name):
    """The current value of preference ``name`` (its default where unset or out of range)."""
    kind, default, _tip = DEFAULTS[name]
    value = getattr(group(), "Get" + kind)(name, default)
    if name in RANGES:
        lo, hi = RANGES[name]
        value = min(max(int(value), lo), hi)
    return value


def set(name, value):     # noqa: A001 - the natural name next to get
    kind = DEFAULTS[name][0]
    getattr(group(), "Set" + kind)(name, value)


def reset(name=None):
    """Forget a preference (or all of them): the defaults apply again."""
    grp = group()
    for key in ([name] if name else DEFAULTS):
        getattr(grp, "Rem" + DEFAULTS[key][0])(key)


def colour(name):
    """``(r, g, b)`` floats in 0..1 of a packed colour preference."""
    v = int(get(name)) & 0xFFFFFFFF
    return ((v >> 24) & 255) / 255.0, ((v >> 16) & 255) / 255.0, ((v >> 8) & 255) / 255.0


def pack_colour(rgb):
    r, g, b = (min(max(int(round(c * 255)), 0), 255) for c in rgb[:3])
    return (r << 24) | (g << 16) | (b << 8) | 255


def max_levels():
    return get("MaxLevels")


def output_point_limit():
    return get("OutputPointLimit")


def debug():
    return bool(get("DebugTracebacks"))
