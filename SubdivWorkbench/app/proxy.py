"""What the feature proxies share: a JSON-safe stored state validated on restore, and small
property helpers.

A proxy's stored state is only ``{"type": TYPE, "version": n}``; everything else lives in the
object's properties. FreeCAD 0.20 on Python 3.11 calls ``__getstate__``/``__setstate__``, newer
versions ``dumps``/``loads``: both names are the same methods here. Nothing is evaluated or
unpickled; a state that is not exactly that shape is refused with a message naming the problem.
"""


import hashlib

import numpy as np

CAGE_PROPERTIES = ("CagePoints", "CageFaceSizes", "CageFaceIndices")


def cage_digest(obj):
    """``"points:faces:hash"`` of the stored cage (``CagePoints`` as float32, sizes, indices):
    kept in the hidden ``CageDigest`` property so that a truncated or padded list in a file
    (FreeCAD fills a short binary list with zeros) is found on restore."""
    pts = np.array([tuple(p) for p in obj.CagePoints], dtype=np.float32).reshape(-1, 3)
    sizes = np.array(list(obj.CageFaceSizes), dtype=np.int64)
    flat = np.array(list(obj.CageFaceIndices), dtype=np.int64)
    h = hashlib.blake2b(digest_size=12)
    for a in (pts, sizes, flat):
        h.update(np.ascontiguousarray(a).tobytes())
        h.update(b"|")
    return f"{len(pts)}:{len(sizes)}:{h.hexdigest()}"


def add_digest_property(obj):
    if "CageDigest" not in obj.PropertiesList:
        obj.addProperty("App::PropertyString", "CageDigest", "Cage",
                        "Counts and checksum of the stored cage (checked on restore)")
    obj.setEditorMode("CageDigest", 2)          # hidden


def update_digest(obj, prop):
    """From ``onChanged``: keep ``CageDigest`` in step with edits of the cage (not while the
    document is being restored: then the file's values are checked against it instead)."""
    if prop not in CAGE_PROPERTIES or "CageDigest" not in obj.PropertiesList:
        return
    doc = getattr(obj, "Document", None)
    if doc is None or getattr(doc, "Restoring", False):
        return
    digest = cage_digest(obj)
    if obj.CageDigest != digest:
        obj.CageDigest = digest


def digest_problem(obj):
    """A message when the restored cage does not match its stored counts/checksum, else None."""
    stored = getattr(obj, "CageDigest", "") or ""
    if not stored:
        return None                              # documents from before the digest
    now = cage_digest(obj)
    if now == stored:
        return None
    try:
        n_pts, n_faces = (int(v) for v in stored.split(":")[:2])
    except ValueError:
        return "the stored cage checksum is malformed (file edited?)"
    have_pts, have_faces = (int(v) for v in now.split(":")[:2])
    if (n_pts, n_faces) != (have_pts, have_faces):
        return (f"the file's cage has {have_pts} points / {have_faces} faces but was saved with "
                f"{n_pts} / {n_faces} (truncated or edited file)")
    return "the file's cage points or faces differ from those saved (truncated or edited file)"


def wrong_type(obj, expected):
    """A message when a proxy was restored onto an object of another type (tampered file)."""
    type_id = getattr(obj, "TypeId", None)
    if type_id != expected:
        return (f"this proxy belongs on a {expected}, but the object is a {type_id} (the file "
                f"was tampered with or comes from another program)")
    return None


def report_state_error(obj, text):
    """Put ``text`` in ``Status`` (added when missing) and the report view."""
    import FreeCAD
    if "Status" not in obj.PropertiesList:
        obj.addProperty("App::PropertyString", "Status", "Status", "Status")
    if obj.Status != text:
        obj.Status = text
    FreeCAD.Console.PrintError(f"{getattr(obj, 'Label', obj)}: {text}\n")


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
