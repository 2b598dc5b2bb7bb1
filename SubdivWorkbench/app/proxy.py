"""What the feature proxies share: a JSON-safe stored state validated on restore, and small
property helpers.

A proxy's stored state is only ``{"type": TYPE, "version": n}``; everything else lives in the
object's properties. FreeCAD 0.20 on Python 3.11 calls ``__getstate__``/``__setstate__``, newer
versions ``dumps``/``loads``: both names are the same methods here. Nothing is evaluated or
unpickled; a state that is not exactly that shape is refused with a message naming the problem.
"""


def check_state(state, type_name, version):
    """Validate a restored proxy state: ``{"type": type_name, "version": 1..version}`` or None."""
    if state is None:
        return
    if not isinstance(state, dict):
        raise ValueError(f"{type_name}: stored state must be a mapping, got "
                         f"{type(state).__name__}")
    unknown = set(state) - {"type", "version"}
    if unknown:
        raise ValueError(f"{type_name}: unknown keys in stored state: {sorted(unknown)}")
    if state.get("type", type_name) != type_name:
        raise ValueError(f"{type_name}: stored state is for {state.get('type')!r}")
    found = state.get("version", version)
    if not isinstance(found, int) or isinstance(found, bool) or not 1 <= found <= version:
        raise ValueError(f"{type_name}: unsupported state version {found!r} "
                         f"(this workbench reads 1..{version})")


class StoredState:
    """Mixin for feature proxies: ``dumps``/``loads`` (and their dunder aliases) of the
    validated state. Subclasses set ``TYPE`` and ``STATE_VERSION`` and may override ``_reset``
    (drop caches when a document is restored). A refused state is kept in ``_state_error`` for
    ``onDocumentRestored`` to report."""

    TYPE = None
    STATE_VERSION = 1

    def _reset(self):
        """Forget what was computed (a restored object recomputes from its properties)."""

    def dumps(self):
        return {"type": self.TYPE, "version": self.STATE_VERSION}

    def loads(self, state):
        self._reset()
        self.Type = self.TYPE
        self._state_error = None
        try:
            check_state(state, self.TYPE, self.STATE_VERSION)
        except ValueError as exc:
            self._state_error = str(exc)
            raise
        return None

    __getstate__ = dumps
    __setstate__ = loads


def set_enum(obj, name, values, default):
    """Make the enumeration property ``name`` offer ``values``, keeping a current value that
    is still offered, else ``default``."""
    values = list(values)
    current = getattr(obj, name)
    if list(obj.getEnumerationsOfProperty(name) or []) != values:
        setattr(obj, name, values)
    setattr(obj, name, current if current in values else default)


def set_if_changed(obj, name, value):
    """Assign a property only when the value differs (no needless touch of the object)."""
    if getattr(obj, name) != value:
        setattr(obj, name, value)
