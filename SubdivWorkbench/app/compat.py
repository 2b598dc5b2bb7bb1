"""FreeCAD's App-level helpers the workbench calls, the same on 0.20.2 and 1.x, in one place.

Only what a test runs on both versions is here (``tests/app/test_app_compat.py``); version
differences handled elsewhere, each with its test:

- Proxy state: 0.20.2 on Python 3.11 calls only ``__getstate__``/``__setstate__``; 1.x prefers
  ``dumps``/``loads``. :class:`.proxy.StoredState` defines both names for the same methods.
- Sub-element names: 1.0 drops an index 0 (``CageEdge0`` -> ``CageEdge``): the GUI numbers its
  sub-elements from 1.
- ``Facet.NeighbourIndices``: "no neighbour" reads back as 2**64 - 1 on 0.20.2 and -1 on 1.0
  (:mod:`.convert` writes 0xFFFFFFFF; readers treat anything out of range as none).
- Part sources: ``OuterWire.OrderedVertexes`` starts at another corner on 1.0; cages are numbered
  by ``shape.Vertexes`` instead (:func:`.convert.cage_data_from_shape`).
- Plain Python start-up: 1.0's Part needs ``Mod/Part`` on ``sys.path``
  (:func:`SubdivWorkbench.headless.start_freecad`).
- Qt: ``from PySide import QtCore, QtGui`` is FreeCAD's own shim in every version.
- Recompute errors: 1.0 prints ``<Label>: <message>`` after a document recompute, 0.20.2 does
  not (:func:`freecad_prints_recompute_errors`, used by :mod:`.failure`).
"""

import FreeCAD


def gui_up():
    """Whether FreeCAD's GUI is running (False in ``freecadcmd`` and plain Python)."""
    return bool(FreeCAD.GuiUp)


def translate(context, text):
    """``text`` translated in ``context`` (the text itself where no translator is loaded)."""
    return FreeCAD.Qt.translate(context, text)


def QT_TRANSLATE_NOOP(context, text):   # noqa: N802 - Qt's name
    """Marks ``text`` for translation (lupdate reads it) and returns it unchanged."""
    return text


def freecad_prints_recompute_errors():
    """Whether ``Document.recompute`` prints ``<Label>: <message>`` for each object left in error
    (FreeCAD 1.0; 0.20.2 prints only the traceback of a Python feature's exception)."""
    try:
        return int(FreeCAD.Version()[0]) >= 1
    except (ValueError, IndexError, TypeError):
        return True


def open_transaction(doc, title):
    """Open an undo step named ``title`` on ``doc`` unless one is open already; whether this call
    opened it (then the caller commits or aborts it, else the outer step's owner does).

    A document that keeps no undo (``UndoMode`` 0, the headless default) gets none: there
    ``openTransaction`` leaves an application-wide active transaction that its
    ``commitTransaction`` does not close (0.20.2 and 1.0), and the next document with undo
    records its changes into that step."""
    if not getattr(doc, "UndoMode", 1):
        return False
    active = FreeCAD.getActiveTransaction() if hasattr(FreeCAD, "getActiveTransaction") \
        else (doc.HasPendingTransaction or None)
    if active:
        return False
    doc.openTransaction(title)
    return True
