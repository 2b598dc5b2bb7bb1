"""Editing the stored cage of a SubdivSurface from macros (the GUI's edit mode calls these too).

>>> import SubdivWorkbench as sw
>>> surf = sw.make_cage_primitive("cube")
>>> sw.extrude_faces(surf, [0], 5.0)               # one undo step, then a recompute
>>> sw.loop_cut(surf, (0, 1), t=0.5)
>>> sw.move_cage_points(surf, [3, 4], delta=(0, 0, 2))

Indices are the stored cage's, 0-based (``CagePoints`` / the face order of ``CageFaceSizes``);
an edge is a vertex pair ``(i, j)`` as :func:`set_sharpness` takes it. Coordinates are the cage's
own (those of ``CagePoints``, before the surface's ``Placement``). The topology operations are
those of :mod:`SubdivWorkbench.core.cage_ops` (which says how the per-edge and per-vertex values
follow); they store the result as a compact cage (unused points dropped) and return the core's
:class:`~SubdivWorkbench.core.cage_ops.Edit`, whose maps and new elements are in the stored
numbering before and after the edit.

Each call is one undo step: it opens a transaction when none is open and commits it after the
recompute; on any error (a refused operation, a failed recompute) it aborts that transaction and
puts the cage properties back, so the document is unchanged. A surface with a ``Source`` takes
its cage from there: edits are refused until :func:`detach_source` copies that cage in.
"""

import os

import numpy as np

import FreeCAD

from ..core import CageError, cage_ops
from ..core import io as cage_io
from . import compat, edgedata
from .surface import is_subdiv_surface

#: the properties an edit may change (saved before, put back on error)
CAGE_PROPERTIES = ("CagePoints", "CageFaceSizes", "CageFaceIndices", "HoleFaces", "Sharpness",
                   "KnotSpacings", "CornerSharpness", "Source")

#: keyword options of :func:`import_cage` that go to the surface (the others go to the reader)
SURFACE_OPTIONS = ("scheme", "levels", "limit", "name")


# ---- moving points (same topology: the cached stencils are reused) -------------------------------
def move_cage_points(surf, indices, delta=None, positions=None):
    """Move cage points ``indices`` by ``delta`` (one vector for all, or one per point) or to
    ``positions`` (one per point, in the order of ``indices``). Vectors may be FreeCAD Vectors,
    Quantities or numbers (mm). Returns ``surf``."""
    _require_editable(surf)
    ids = _point_ids(surf, indices)
    if (delta is None) == (positions is None):
        raise CageError("move_cage_points: give either delta or positions")

    def run():
        pts = _stored_points(surf)
        if delta is not None:
            d = _vectors(delta, "delta")
            if d.shape not in ((3,), (len(ids), 3)):
                raise CageError(f"delta must be one vector or {len(ids)}, got shape {d.shape}")
            pts[ids] += d
        else:
            p = _vectors(positions, "positions")
            if p.shape != (len(ids), 3):
                raise CageError(f"positions must be {len(ids)} vectors, got shape {p.shape}")
            pts[ids] = p
        _set_points(surf, pts)
        return surf
    return _one_step(surf, "Move cage points", run)


def transform_cage_points(surf, indices, scale=1.0, rotation=None, center=None):
    """Scale (a number, or three per axis) and then rotate cage points ``indices`` about
    ``center`` (default: their centroid). ``rotation``: ``(axis, degrees)`` or a
    ``FreeCAD.Rotation``. Returns ``surf``."""
    _require_editable(surf)
    ids = _point_ids(surf, indices)
    m = _rotation_matrix(rotation)
    try:
        s = np.broadcast_to(np.asarray(_numbers(scale), dtype=float), (3,))
    except (TypeError, ValueError):
        raise CageError(f"scale must be a number or three numbers, got {scale!r}") from None
    if not np.isfinite(s).all():
        raise CageError(f"scale must be finite, got {scale!r}")

    def run():
        pts = _stored_points(surf)
        c = pts[ids].mean(axis=0) if center is None else _vectors(center, "center")
        if c.shape != (3,):
            raise CageError(f"center must be one vector, got shape {c.shape}")
        pts[ids] = c + ((pts[ids] - c) * s) @ m.T
        _set_points(surf, pts)
        return surf
    return _one_step(surf, "Transform cage points", run)


# ---- topology operations -------------------------------------------------------------------------
def extrude_faces(surf, faces, distance, individual=False):
    """Extrude cage ``faces`` by ``distance`` along their normals, adjacent ones as one region
    (``individual=True``: each face on its own; see
    :func:`SubdivWorkbench.core.cage_ops.extrude_faces`)."""
    return _reshape(surf, "Extrude faces", cage_ops.extrude_faces, faces=faces,
                    args=(_number(distance, "distance"),),
                    kwargs={"individual": bool(individual)})


def inset_faces(surf, faces, amount, individual=False):
    """Inset cage ``faces`` by ``amount`` as one region (a ring of quads inside their rim;
    ``individual=True``: each face on its own)."""
    return _reshape(surf, "Inset faces", cage_ops.inset_faces, faces=faces,
                    args=(_number(amount, "amount"),),
                    kwargs={"individual": bool(individual)})


def loop_cut(surf, edge, t=0.5):
    """Insert an edge loop across the quad ring through ``edge`` = (i, j), at ``t`` from i."""
    return _reshape(surf, "Loop cut", cage_ops.loop_cut, edge=edge, args=(t,))


def split_edge(surf, edge, t=0.5):
    """Split cage ``edge`` = (i, j) by a new point at ``i + t (j - i)``."""
    return _reshape(surf, "Split edge", cage_ops.split_edge, edge=edge, args=(t,))


def delete_faces(surf, faces):
    """Delete cage ``faces`` (their edges become boundary; points left unused are dropped)."""
    return _reshape(surf, "Delete faces", cage_ops.delete_faces, faces=faces)


def merge_vertices(surf, i, j, at="center"):
    """Merge cage vertex ``j`` into ``i`` (at the midpoint; ``at="first"``/``"last"``: at i / j)."""
    return _reshape(surf, "Merge vertices", cage_ops.merge_vertices, vertices=(i, j),
                    args=(), kwargs={"at": at})


def detach_source(surf):
    """Copy the Source's cage into the stored cage and remove the link (one undo step): the
    surface stays the same and its cage becomes editable. The per-edge and per-vertex values,
    keyed by the same vertex numbers, are kept. Returns ``surf``."""
    _require(surf)
    if surf.Source is None:
        raise CageError(f"{surf.Label} has no Source to detach (its cage is already stored)")

    def run():
        surf.Proxy.build_cage(surf)          # writes the Source's cage (local coordinates)
        surf.Source = None
        return surf
    return _one_step(surf, "Detach cage from source", run)


# ---- files ---------------------------------------------------------------------------------------
def import_cage(path, doc=None, **options):
    """A new SubdivSurface with the cage of an OBJ (OpenSubdiv tags kept: creases, corners,
    holes, knots, boundary mode, crease method), OFF or PLY file, read by the workbench's own
    reader (no Mesh import: polygons and tags stay). ``options``: ``scheme``, ``levels``,
    ``limit``, ``name`` for the surface; the others (``boundary``, ``sharpness``, ...) go to
    :func:`SubdivWorkbench.core.io.read`. One undo step; returns the object."""
    from . import api
    surface = {k: options.pop(k) for k in SURFACE_OPTIONS if k in options}
    cage = cage_io.read(path, **options)
    doc = api._document(doc)
    label = os.path.splitext(os.path.basename(os.fspath(path)))[0] or "Cage"
    own = _open(doc, "Import cage")
    made = []
    try:
        surf = api.make_subdiv_surface(
            points=cage.points, faces=cage.faces, scheme=surface.get("scheme", "catmull-clark"),
            levels=surface.get("levels", 3), doc=doc, limit=surface.get("limit", True),
            boundary=cage.boundary, name=surface.get("name", "SubdivCage"), recompute=False)
        made.append(surf)
        surf.Label = label
        surf.CreaseMethod = cage.crease_method
        surf.DefaultKnotSpacing = cage.default_knot
        _store_values(surf, cage)
        doc.recompute()
        _check_recomputed(surf)
    except Exception:
        if own:
            doc.abortTransaction()
        for obj in made:
            if doc.getObject(obj.Name) is not None:
                doc.removeObject(obj.Name)
        raise
    if own:
        doc.commitTransaction()
    return surf


def export_cage(surf, path):
    """Write ``surf``'s current cage to ``path`` (.obj with every tag, .off, .ply; the format from
    the extension). Works with a Source too (its cage is written). Returns ``path``."""
    _require(surf)
    cage = surf.Proxy.cage(surf)
    cage_io.write(cage, path)
    return path


# ---- the one undo step ---------------------------------------------------------------------------
def _open(doc, title):
    """Open a transaction named ``title`` unless one is open; whether this call opened it (none on
    a document without undo: :func:`.compat.open_transaction`)."""
    return compat.open_transaction(doc, title)


def _one_step(surf, title, fn):
    doc = surf.Document
    saved = {name: _copy(getattr(surf, name)) for name in CAGE_PROPERTIES}
    own = _open(doc, title)
    try:
        result = fn()
        doc.recompute()
        _check_recomputed(surf)
    except Exception:
        if own:
            doc.abortTransaction()
        if _restore(surf, saved) or not surf.isValid() or "Touched" in surf.State:
            doc.recompute()              # back to the previous mesh and a valid state
        raise
    if own:
        doc.commitTransaction()
    return result


def _check_recomputed(surf):
    if not surf.isValid() or str(surf.Status).startswith("Error"):
        raise CageError(f"{surf.Label}: the recompute failed: {surf.Status}")


def _copy(value):
    if isinstance(value, dict):
        return dict(value)
    if isinstance(value, list):
        return list(value)
    return value


def _restore(surf, saved):
    """Put the saved properties back where they differ; whether any did."""
    changed = False
    for name, value in saved.items():
        now = getattr(surf, name)
        if name == "CagePoints":
            same = len(now) == len(value) and all(a == b for a, b in zip(now, value))
        else:
            same = now == value
        if not same:
            setattr(surf, name, value)
            changed = True
    return changed


# ---- helpers -------------------------------------------------------------------------------------
def _require(surf):
    if not is_subdiv_surface(surf):
        raise TypeError(f"{getattr(surf, 'Label', surf)!r} is not a SubdivSurface")


def _require_editable(surf):
    _require(surf)
    if surf.Source is not None:
        raise CageError(f"{surf.Label} takes its cage from {surf.Source.Label}: run "
                        f"detach_source({surf.Name}) (Detach cage) first to edit the cage")


def _stored_points(surf):
    return np.array([tuple(p) for p in surf.CagePoints], dtype=float).reshape(-1, 3)


def _set_points(surf, pts):
    if not np.isfinite(pts).all():
        raise CageError("the edit gives NaN or infinite cage points")
    surf.CagePoints = [FreeCAD.Vector(*p) for p in pts.tolist()]


def _point_ids(surf, indices):
    n = len(surf.CagePoints)
    ids = edgedata.vertex_ids(indices)
    if not ids:
        raise CageError("no cage points given")
    bad = [i for i in ids if i >= n]
    if bad:
        raise CageError(f"cage points out of range 0..{n - 1}: {bad[:8]}", bad)
    if len(set(ids)) != len(ids):
        raise CageError(f"a cage point is given more than once: {ids}")
    return np.array(ids, dtype=np.int64)


def _numbers(value):
    """A Vector, Quantity, number or a sequence of them as plain floats (nested lists)."""
    if hasattr(value, "x") and hasattr(value, "y") and hasattr(value, "z"):
        return [float(value.x), float(value.y), float(value.z)]
    if hasattr(value, "Value"):                           # FreeCAD.Units.Quantity
        return float(value.Value)
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_numbers(v) for v in value]
    return float(value)


def _vectors(value, what):
    try:
        arr = np.asarray(_numbers(value), dtype=float)
    except (TypeError, ValueError):
        raise CageError(f"{what} must be vectors or numbers, got {value!r}") from None
    if not np.isfinite(arr).all():
        raise CageError(f"{what} must be finite, got {value!r}")
    return arr


def _number(value, what):
    try:
        return float(_numbers(value))
    except (TypeError, ValueError):
        raise CageError(f"{what} must be a number, got {value!r}") from None


def _rotation_matrix(rotation):
    if rotation is None:
        return np.eye(3)
    if not isinstance(rotation, FreeCAD.Rotation):
        try:
            axis, degrees = rotation
            axis = FreeCAD.Vector(*_numbers(axis))
            degrees = _number(degrees, "rotation angle")
        except (TypeError, ValueError):
            raise CageError(f"rotation must be (axis, degrees) or a FreeCAD.Rotation, got "
                            f"{rotation!r}") from None
        if axis.Length == 0:
            raise CageError("rotation axis must not be zero")
        rotation = FreeCAD.Rotation(axis, degrees)
    m = rotation.toMatrix()
    return np.array([[m.A11, m.A12, m.A13], [m.A21, m.A22, m.A23], [m.A31, m.A32, m.A33]])


def _reshape(surf, title, op, faces=None, edge=None, vertices=None, args=(), kwargs=None):
    """Run the core operation ``op`` on ``surf``'s cage and store the result (one undo step)."""
    _require_editable(surf)

    def run():
        cage = surf.Proxy.cage(surf)
        pm = cage.point_map if cage.point_map is not None else np.arange(cage.n_vertices)
        pm = np.asarray(pm, dtype=np.int64)

        def vertex(i):
            if not 0 <= i < len(pm) or pm[i] < 0:
                raise CageError(f"{i} is not a vertex of the cage (0..{len(pm) - 1}, used by "
                                f"a face)", [i])
            return int(pm[i])
        if faces is not None:
            first = (cage_ops._int_array(faces, "faces"),)
        elif edge is not None:
            pair = edgedata.edge_pairs([edge])[0]
            first = ((vertex(pair[0]), vertex(pair[1])),)
        else:
            first = tuple(vertex(int(v)) for v in edgedata.vertex_ids(list(vertices)))
        edit = op(cage, *first, *args, **(kwargs or {}))
        _store(surf, edit.cage)
        # maps from the stored numbering before the edit
        edit.point_map = np.where(pm >= 0, edit.point_map[np.maximum(pm, 0)], -1)
        return edit
    return _one_step(surf, title, run)


def _store(surf, cage):
    from . import convert
    convert.store_cage(surf, cage.points, cage.faces)
    _store_values(surf, cage)


def _store_values(surf, cage):
    fmt = edgedata.format_value
    surf.Sharpness = {edgedata.key(min(i, j), max(i, j)): fmt(s)
                      for (i, j), s in cage.sharpness.items()}
    surf.KnotSpacings = {edgedata.key(i, j): fmt(d) for (i, j), d in cage.knots.items()}
    surf.CornerSharpness = {str(i): fmt(s) for i, s in cage.corner_sharpness.items()}
    surf.HoleFaces = [int(f) for f in np.flatnonzero(cage.face_holes)]


__all__ = ["delete_faces", "detach_source", "export_cage", "extrude_faces", "import_cage",
           "inset_faces", "loop_cut", "merge_vertices", "move_cage_points", "split_edge",
           "transform_cage_points"]
