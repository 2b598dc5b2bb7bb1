"""Progress and cancel for long work, without the core knowing FreeCAD.

The core takes a plain callable ``progress(done, total)`` (``Subdivider.plan``,
``analysis.report``) and calls it between steps; the callable may raise
:class:`~SubdivWorkbench.core.Cancelled` to stop the work. This module makes such callables:

>>> with progress.task("Subdividing", 5) as step:
...     plan = sub.plan(cage, 5, progress=step)

Headless the task only counts. In the GUI, :mod:`SubdivWorkbench.gui.progress_dialog` installs a
reporter (a window-modal ``QProgressDialog`` with a Cancel button, shown when the work lasts more
than about a second). A cancel raises ``Cancelled`` inside the work; the feature keeps its previous
result and :func:`cancel_count` goes up, so that a command (which never sees an exception raised
inside ``execute``) can abort its undo step.
"""

from ..core import Cancelled

#: ``factory(text, total) -> reporter`` with ``update(done, total) -> bool`` (False: cancel) and
#: ``close()``; None headless
_factory = None
_cancels = 0
_depth = 0


def install(factory):
    """Use ``factory`` for the tasks started from now on (None: count only)."""
    global _factory
    _factory = factory


def cancel_count():
    """How many tasks were cancelled so far (compare before and after an action)."""
    return _cancels


class Task:
    """A progress callable with a reporter; a context manager that closes it."""

    def __init__(self, text, total=0, show=True):
        self.text, self.total = text, int(total)
        self.reporter = None
        self.cancelled = False
        if show and _factory is not None and _depth == 0:
            self.reporter = _factory(text, self.total)

    def __call__(self, done, total=None):
        if total is not None:
            self.total = int(total)
        if self.reporter is not None and not self.reporter.update(int(done), self.total):
            self.cancelled = True
        if self.cancelled:
            raise Cancelled(f"{self.text}: cancelled")

    def __enter__(self):
        global _depth
        _depth += 1          # nested tasks (a shape recomputing its surface) share the outer one
        return self

    def __exit__(self, kind, exc, tb):
        global _depth, _cancels
        _depth -= 1
        if self.reporter is not None:
            self.reporter.close()
            self.reporter = None
        if kind is not None and issubclass(kind, Cancelled):
            _cancels += 1
        return False


def task(text, total=0, show=True):
    return Task(text, total, show)
