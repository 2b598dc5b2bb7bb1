"""What a failed or cancelled recompute, or a refused action, tells the user: one line (in
``Status`` too for a recompute) in the report view, the Python traceback only with the
``DebugTracebacks`` preference.

FreeCAD marks an object invalid only when its ``execute`` raises (0.20.2 and 1.0 alike: no Python
call sets the error state), and then ``FeaturePythonImp::execute`` prints that exception with its
traceback (``Base::PyException::reportException``: a console error on 0.20.2, a "developer" error
on 1.0, both shown in the report view). After a ``Document.recompute`` FreeCAD 1.0 also prints
``<Label>: <message>`` for every object left in error; 0.20.2 prints nothing more.

So ``execute`` catches the real error and passes it to :func:`report`, which writes ``Status``,
prints the one line where FreeCAD will not (:func:`.compat.freecad_prints_recompute_errors`), and
returns the :class:`RecomputeFailed` that ``execute`` raises. While FreeCAD prints its traceback
of it the console's error output is switched off (``Console.SetStatus(observer, "Err", False)``,
the documented per-observer switch) and switched back on as soon as FreeCAD says the object or the
document was recomputed (a document observer), at the next report, or (GUI) at the next turn of
the event loop, whichever comes first. Errors other objects print in that window, between this
object's failure and the next recomputed object, are not shown (FreeCAD 1.0 still lists them
after the recompute). With the debug preference nothing is silenced and the original error is
raised, with its whole traceback.
"""

import traceback

import FreeCAD

from ..core import CageError, Cancelled
from . import compat, preferences


class RecomputeFailed(RuntimeError):
    """A recompute that failed for the reason in the message (already reported)."""


#: Console observers of 0.20.2, which cannot list them (1.0: ``Console.GetObservers()``)
KNOWN_OBSERVERS = ("Console", "ReportOutput", "File", "GUIConsole", "NotificationArea")
_silenced = {}              # observer -> its "Err" switch before :func:`_silence`
_watcher = None


def reason(exc):
    """The user's text for an error: CageError messages as they are, others with their type."""
    if isinstance(exc, (CageError, Cancelled)):
        return str(exc)
    return f"{type(exc).__name__}: {exc}"


def report(obj, exc, set_status):
    """Write the failure of ``obj``'s recompute to ``Status`` (through ``set_status(text)``) and,
    once, to the report view; return the exception ``execute`` should raise."""
    restore()                              # a window left open by an earlier failure ends here
    if isinstance(exc, Cancelled):
        text = "Cancelled: the previous result is kept; recompute to try again"
        set_status(text)
        if not _freecad_prints(obj):
            FreeCAD.Console.PrintWarning(f"{obj.Label}: {text}\n")
        error = RecomputeFailed(text)
    else:
        why = reason(exc)
        text = f"recompute failed: {why}"
        set_status(f"Error: {why}")
        if not _freecad_prints(obj):
            FreeCAD.Console.PrintError(f"{obj.Label}: {text}\n")
        if preferences.debug():
            return exc                     # FreeCAD prints its whole traceback
        error = RecomputeFailed(text)
    if _called_by_recompute(obj):
        _silence()
    return error


def _called_by_recompute(obj):
    """Whether FreeCAD's recompute runs ``obj``'s execute (it then prints what execute raises);
    False where Python called the proxy's execute itself."""
    try:
        return "Recompute" in obj.State
    except Exception:                      # noqa: BLE001 - an object being deleted
        return False


def _freecad_prints(obj):
    """Whether FreeCAD itself prints ``<Label>: <message>`` for this failure (1.0, at the end of
    a document recompute; not for ``obj.recompute()`` or on 0.20.2)."""
    if not compat.freecad_prints_recompute_errors() or not _called_by_recompute(obj):
        return False
    return bool(getattr(getattr(obj, "Document", None), "Recomputing", False))


def _observers():
    listed = getattr(FreeCAD.Console, "GetObservers", None)
    names = list(listed()) if listed is not None else list(KNOWN_OBSERVERS)
    return [n for n in names if FreeCAD.Console.GetStatus(n, "Err") is not None]


def _silence():
    """Switch the console's error output off until :func:`restore` (see the module text)."""
    global _watcher
    if _silenced:
        return
    if _watcher is None:
        _watcher = _RecomputeWatcher()
        FreeCAD.addDocumentObserver(_watcher)
    for name in _observers():
        _silenced[name] = bool(FreeCAD.Console.GetStatus(name, "Err"))
        FreeCAD.Console.SetStatus(name, "Err", False)
    if compat.gui_up():
        from PySide import QtCore
        QtCore.QTimer.singleShot(0, restore)


def restore():
    """Switch the error output silenced by :func:`_silence` back to what it was."""
    while _silenced:
        name, was = _silenced.popitem()
        try:
            FreeCAD.Console.SetStatus(name, "Err", was)
        except Exception:                  # noqa: BLE001 - that observer has gone since
            pass


def silenced():
    """Whether the console's error output is switched off right now (for tests)."""
    return bool(_silenced)


class _RecomputeWatcher:
    """Ends the silence when FreeCAD reports a recomputed object or document."""

    def slotRecomputedObject(self, obj):          # noqa: N802 - FreeCAD's names
        restore()

    def slotRecomputedDocument(self, doc):        # noqa: N802
        restore()


def refused(what, exc):
    """Report a user action that was refused or failed (an export to a missing folder or with a
    bad extension, a cage file that cannot be read, an edit of a linked cage): one line
    ``SubdivWorkbench: <what>: <reason>`` in the report view (our own ``ValueError``/``OSError``
    messages as they are), the traceback too under the debug preference. Each error is reported
    once, however many layers (undo step, panel, command) pass it on: False when it already was."""
    restore()
    if getattr(exc, "_subdiv_reported", False):
        return False
    try:
        exc._subdiv_reported = True
    except AttributeError:           # an exception type without a __dict__
        pass
    why = str(exc) if isinstance(exc, (ValueError, OSError)) else reason(exc)
    FreeCAD.Console.PrintError(f"SubdivWorkbench: {what}: {why}\n")
    if preferences.debug():
        FreeCAD.Console.PrintError("".join(traceback.format_exception(type(exc), exc,
                                                                      exc.__traceback__)))
    return True
