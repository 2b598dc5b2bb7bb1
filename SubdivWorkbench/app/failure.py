"""What a failed or cancelled recompute tells the user: one line in ``Status`` and one in the report
view, the Python traceback only with the ``DebugTracebacks`` preference.

FreeCAD marks an object invalid only when its ``execute`` raises, and prints the traceback of that
exception. So ``execute`` catches the real error, reports it with :func:`report`, and raises the
short :class:`RecomputeFailed` that :func:`report` returns from its own top level (a traceback of
one frame); with the debug preference it re-raises the original error instead.
"""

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
