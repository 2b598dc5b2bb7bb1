"""Errors raised by the core. Every message names the problem and the offending indices."""


class CageError(ValueError):
    """A control cage (or a request on it) that cannot give a valid surface.

    ``indices`` holds the offending elements (faces, edges as pairs, or vertices) where known.
    """

    def __init__(self, message, indices=None):
        super().__init__(message)
        self.indices = indices


class Cancelled(Exception):
    """Long work stopped on request: a progress callable (``progress(done, total)``, called by
    the core between steps) raises it to cancel. Nothing the work was making is kept."""


def _short(items, limit=8):
    """``items`` as a short text: the first ``limit`` of them and how many more."""
    items = [tuple(int(v) for v in x) if hasattr(x, "__len__") else int(x) for x in items]
    text = ", ".join(str(x) for x in items[:limit])
    if len(items) > limit:
        text += f", ... ({len(items) - limit} more)"
    return text


def fail(problem, items):
    """Raise a :class:`CageError` that says ``problem: item, item, ...``."""
    items = list(items)
    raise CageError(f"{problem}: {_short(items)}", indices=items)
