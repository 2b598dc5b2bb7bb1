"""Per-edge values kept by cage edge: ``{"i-j": "value"}`` maps (FreeCAD ``App::PropertyMap``).

Sharpness is undirected (the key has ``i < j``); knot spacings are directed: ``"i-j"`` is the
interval at vertex ``i`` for edge ij (quadratic NURSS reads each end, cubic one value per edge, so
:func:`set_values` writes both ends unless told otherwise). Values are text so that the property
editor can show them; ``"inf"`` is an infinitely sharp crease.
"""

import math

import numpy as np

from ..core import CageError


def key(i, j):
    return f"{int(i)}-{int(j)}"


def parse_key(text):
    """``"i-j"`` -> ``(i, j)``; raises :class:`CageError` on anything else."""
    parts = str(text).split("-")
    if len(parts) != 2 or not all(p.strip().isdecimal() for p in parts):
        raise CageError(f"edge key {text!r} is not of the form 'i-j' (two vertex numbers)")
    i, j = int(parts[0]), int(parts[1])
    if i == j:
        raise CageError(f"edge key {text!r} joins a vertex to itself")
    return i, j


def parse_value(text, what, k):
    try:
        value = float(str(text).strip())
    except ValueError:
        raise CageError(f"{what}[{k!r}] = {text!r} is not a number") from None
    if math.isnan(value) or value < 0:
        raise CageError(f"{what}[{k!r}] = {text!r} must be >= 0")
    return value


def format_value(value):
    value = float(value)
    if math.isinf(value):
        return "inf"
    return repr(value)


def edge_pairs(edges):
    """``edges`` (pairs, or ``"i-j"`` keys) as a list of int pairs."""
    out = []
    for e in edges:
        if isinstance(e, str):
            out.append(parse_key(e))
        else:
            if isinstance(e, np.ndarray):
                e = e.tolist()
            if not isinstance(e, (tuple, list)) or len(e) != 2 or not all(
                    isinstance(v, (int, np.integer)) and not isinstance(v, (bool, np.bool_))
                    and v >= 0 for v in e):
                raise CageError(f"edge {e!r} is not a vertex pair (i, j) of ints >= 0")
            i, j = int(e[0]), int(e[1])
            if i == j:
                raise CageError(f"edge {e!r} joins a vertex to itself")
            out.append((i, j))
    return out


def set_values(mapping, edges, value, directed):
    """A copy of ``mapping`` with ``value`` (None: removed) on ``edges``.

    ``directed`` False writes one key per edge with ``i < j``; True writes ``i-j`` only; ``"both"``
    writes ``i-j`` and ``j-i``.
    """
    out = dict(mapping)
    for i, j in edge_pairs(edges):
        if directed is True:
            keys = [key(i, j)]
        elif directed == "both":
            keys = [key(i, j), key(j, i)]
        else:
            keys = [key(min(i, j), max(i, j))]
            out.pop(key(max(i, j), min(i, j)), None)
        for k in keys:
            if value is None:
                out.pop(k, None)
            else:
                if not isinstance(value, (int, float)) or math.isnan(value) or value < 0:
                    raise CageError(f"edge value must be a number >= 0, got {value!r}")
                out[k] = format_value(value)
    return out


def resolve(mapping, cage, what):
    """``({(i, j): value} on edges of ``cage``, [stale keys])`` from a property map.

    Keys use the stored cage's vertex numbers; ``cage.point_map`` (unused points dropped) is
    applied. Keys that are not edges of ``cage`` are returned as stale.
    """
    items = [(k, parse_key(k), parse_value(v, what, k)) for k, v in dict(mapping).items()]
    if not items:
        return {}, []
    pairs = np.array([p for _, p, _ in items], dtype=np.int64)
    pm = cage.point_map if cage.point_map is not None else np.arange(cage.n_vertices)
    inside = (pairs >= 0).all(axis=1) & (pairs < len(pm)).all(axis=1)
    mapped = np.where(inside[:, None], pm[np.clip(pairs, 0, max(len(pm) - 1, 0))], -1)
    ids = cage.topology.edge_lookup(mapped)
    values, stale = {}, []
    for (k, p, v), e in zip(items, ids.tolist()):
        if e < 0:
            stale.append(k)
        else:
            values[p] = v
    return values, stale


# ---- per-vertex values (corner sharpness): {"i": "value"} ----------------------------------------
def parse_vertex_key(text):
    """``"i"`` -> ``i``; raises :class:`CageError` on anything else."""
    if not str(text).strip().isdecimal():
        raise CageError(f"vertex key {text!r} is not a vertex number")
    return int(str(text).strip())


def vertex_ids(vertices):
    """``vertices`` (ints or ``"i"`` keys) as a list of ints."""
    out = []
    for v in ([vertices] if isinstance(vertices, (int, np.integer, str)) else vertices):
        if isinstance(v, str):
            out.append(parse_vertex_key(v))
            continue
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 0:
            raise CageError(f"vertex {v!r} is not a vertex number (int >= 0)")
        out.append(int(v))
    return out


def set_vertex_values(mapping, vertices, value):
    """A copy of ``mapping`` with ``value`` (None: removed) at ``vertices``."""
    out = dict(mapping)
    if value is not None and (isinstance(value, bool) or not isinstance(value, (int, float))
                              or math.isnan(value) or value < 0):
        raise CageError(f"vertex value must be a number >= 0, got {value!r}")
    for i in vertex_ids(vertices):
        if value is None:
            out.pop(str(i), None)
        else:
            out[str(i)] = format_value(value)
    return out


def resolve_vertices(mapping, cage, what):
    """``({i: value} at vertices of ``cage``, [stale keys])`` from a property map keyed by the
    stored cage's vertex numbers (``cage.point_map`` is applied by the :class:`Cage` itself).
    Keys of vertices that are no longer in the cage (out of range, unused) are stale."""
    items = [(k, parse_vertex_key(k), parse_value(v, what, k)) for k, v in dict(mapping).items()]
    pm = cage.point_map if cage.point_map is not None else np.arange(cage.n_vertices)
    values, stale = {}, []
    for k, i, v in items:
        if i < len(pm) and pm[i] >= 0:
            values[i] = v
        else:
            stale.append(k)
    return values, stale


# ---- following values across a renumbering: by geometry ------------------------------------------
def _match_points(old_points, new_points, tolerance):
    """For each old point the new point within ``tolerance`` (nearest), or -1."""
    from scipy.spatial import cKDTree
    old = np.asarray(old_points, dtype=float).reshape(-1, 3)
    new = np.asarray(new_points, dtype=float).reshape(-1, 3)
    if len(old) == 0 or len(new) == 0:
        return np.full(len(old), -1, dtype=np.int64)
    dist, idx = cKDTree(new).query(old, distance_upper_bound=float(tolerance))
    return np.where(np.isfinite(dist), idx, -1).astype(np.int64)


def remap(old_points, old_faces, new_points, new_faces, values, tolerance):
    """Per-edge, per-vertex and per-face values moved from one cage numbering to another by
    geometry: a key follows the cage element that lies at the same place (within
    ``tolerance``) in the new cage. Nothing is guessed: a value whose element has no match
    (moved, split, removed) is returned as lost, never put on another element.

    ``values``: ``{name: (kind, mapping)}`` with kind ``"edge"`` (``{"i-j": v}``, directed or not:
    the direction is kept), ``"vertex"`` (``{"i": v}``) or ``"face"`` (a list of face numbers).
    Returns ``({name: new mapping or list}, {name: [lost keys]})``.
    """
    old_points = np.asarray(old_points, dtype=float).reshape(-1, 3)
    to_new = _match_points(old_points, new_points, tolerance)
    new_edges = {(a, b) for f in new_faces for a, b in zip(f, tuple(f[1:]) + tuple(f[:1]))}
    new_edges |= {(b, a) for a, b in new_edges}
    face_of = {frozenset(int(v) for v in f): k for k, f in enumerate(new_faces)}
    out, lost = {}, {}
    for name, (kind, mapping) in values.items():
        moved, gone = ({} if kind != "face" else []), []
        items = list(mapping) if kind == "face" else list(dict(mapping).items())
        for item in items:
            if kind == "edge":
                k, v = item
                i, j = parse_key(k)
                a = int(to_new[i]) if i < len(to_new) else -1
                b = int(to_new[j]) if j < len(to_new) else -1
                if a >= 0 and b >= 0 and (a, b) in new_edges:
                    moved[key(a, b)] = v
                else:
                    gone.append(k)
            elif kind == "vertex":
                k, v = item
                i = parse_vertex_key(k)
                a = int(to_new[i]) if i < len(to_new) else -1
                if a >= 0:
                    moved[str(a)] = v
                else:
                    gone.append(k)
            else:
                f = int(item)
                ids = [int(to_new[v]) if 0 <= v < len(to_new) else -1
                       for v in (old_faces[f] if 0 <= f < len(old_faces) else [-1])]
                target = face_of.get(frozenset(ids), -1) if min(ids) >= 0 else -1
                if target >= 0:
                    moved.append(target)
                else:
                    gone.append(str(f))
        out[name] = sorted(moved) if kind == "face" else moved
        lost[name] = gone
    return out, lost
