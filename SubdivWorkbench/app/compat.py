"""Every FreeCAD version switch in one place (0.20.2 and 1.x).

What differs, and how this module hides it:

- Proxy state: 0.20.2 on Python 3.11 calls only ``__getstate__``/``__setstate__``; 1.x prefers
  ``dumps``/``loads``. Proxies define ``dumps``/``loads`` and alias the dunders (no switch needed).
- Translation: ``FreeCAD.Qt.translate`` / ``QT_TRANSLATE_NOOP`` exist from 0.20 on; a plain
  fallback keeps the App layer importable where they do not.
- Mesh hand-over: the BMS reader (``MeshKernel::Read``) is the fast route; the counts are checked
  after reading and :mod:`.convert` falls back to the Python-list route if a version reads it
  differently (see ``BMS_VERSIONS``).
- Qt: ``from PySide import QtCore, QtGui`` is FreeCAD's own shim in every version (QtWidgets
  classes are reachable through ``QtGui``).
"""

import FreeCAD

VERSION = tuple(int(x) if x.isdigit() else 0 for x in FreeCAD.Version()[:3])

#: FreeCAD versions whose BMS layout was checked (magic 0xA0B0C0D0, version 0x010000).
BMS_VERSIONS = ((0, 20), (0, 21), (0, 22), (1, 0), (1, 1))


def gui_up():
    return bool(getattr(FreeCAD, "GuiUp", False))


def _qt():
    return getattr(FreeCAD, "Qt", None)


def translate(context, text):
    """``text`` translated in ``context`` (the text itself where no translator is loaded)."""
    qt = _qt()
    if qt is not None and hasattr(qt, "translate"):
        return qt.translate(context, text)
    return text


def QT_TRANSLATE_NOOP(context, text):   # noqa: N802 - Qt's name
    """Marks ``text`` for translation (lupdate reads it) and returns it unchanged."""
    return text
