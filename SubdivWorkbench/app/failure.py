"""What a failed or cancelled recompute, or a refused action, tells the user: one line (in
``Status`` too for a recompute) in the report view, the Python traceback only with the
``DebugTracebacks`` preference.

FreeCAD marks an object invalid only when its ``execute`` raises, and prints the traceback of that
exception. So ``execute`` catches the real error, reports it with :func:`report`, and raises the
short :class:`RecomputeFailed` that :func:`report` returns from its own top level (a traceback of
one frame); with the debug preference it re-raises the original error instead.
"""

import traceback

import FreeCAD

from ..core import CageError, Cancelled
from . import preferences


class RecomputeFailed(RuntimeError):
    """A recompute that failed for the reason in the message (already reported)."""


def reason(exc):
    """The user's text for an error: CageError messages as they are, others with their type."""
    if isinstance(exc, (CageError, Cancelled)):
        return str(exc)
    return f"{type(exc).__name__}: {exc}"


def report(obj, exc, set_status):
    """Write the failure of ``obj``'s recompute to ``Status`` (through ``set_status(text)``) and to
    the report view; return the exception ``execute`` should raise."""
    if isinstance(exc, Cancelled):
        text = "Cancelled: the previous result is kept; recompute to try again"
        set_status(text)
        FreeCAD.Console.PrintWarning(f"{obj.Label}: {text}\n")
        return RecomputeFailed("cancelled")
    why = reason(exc)
    set_status(f"Error: {why}")
    FreeCAD.Console.PrintError(f"{obj.Label}: recompute failed: {why}\n")
    if preferences.debug():
        return exc                  # FreeCAD prints its whole traceback
    return RecomputeFailed(why)         # FreeCAD 1.0 puts the label in front itself


def refused(what, exc):
    """Report a user action that was refused or failed (an export to a missing folder or with a
    bad extension, a cage file that cannot be read, an edit of a linked cage): one line
    ``SubdivWorkbench: <what>: <reason>`` in the report view (our own ``ValueError``/``OSError``
    messages as they are), the traceback too under the debug preference. Each error is reported
    once, however many layers (undo step, panel, command) pass it on: False when it already was."""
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
