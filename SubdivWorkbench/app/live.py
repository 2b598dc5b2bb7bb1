"""Live preview of a ``SubdivSurface`` while its cage points are dragged (no document change).

:class:`LivePreview` takes the surface's cached :class:`~SubdivWorkbench.core.stencils.Plan`
(the one the last recompute built, found under its topology key) and maps moved cage points to
surface points with a sparse product only: no topology rebuild. A surface heavier than the
preview level cap (the preference ``PreviewLevel`` in
``User parameter:BaseApp/Preferences/Mod/SubdivWorkbench``; a negative value turns the cap off)
is previewed with a plan of that many levels, built once per drag topology and cached here; the
full level comes back with the recompute on release.

>>> live = LivePreview(surf)              # at the start of a drag
>>> pos = live.positions(cage_points)     # (m, 3) surface points, local coordinates
>>> live.triangles                        # (t, 3) int32, fixed while the topology is
"""

import numpy as np

from ..core import make_subdivider
from ..core.schemes._sharp import visible_faces
from ..core.stencils import csr_apply

PARAM_PATH = "User parameter:BaseApp/Preferences/Mod/SubdivWorkbench"
#: the preview level used when the preference is not set
DEFAULT_PREVIEW_LEVEL = 2
#: compose the level steps into one matrix up to this many output points (faster per update)
COMPOSE_POINTS = 300_000

#: (topology key, level) -> (plan, triangles, neighbours, composed matrix or None); a few entries
_CACHE = {}
_CACHE_SIZE = 4


def preview_level():
    """The preference ``PreviewLevel`` (None: no cap)."""
    import FreeCAD
    value = FreeCAD.ParamGet(PARAM_PATH).GetInt("PreviewLevel", DEFAULT_PREVIEW_LEVEL)
    return None if value < 0 else int(value)


class LivePreview:
    """Surface points of ``obj`` for moved cage points, from a cached plan.

    ``cap``: the preview level cap (default: the preference; ``None``: full level).
    ``level`` is the level previewed, ``full`` whether that is the surface's own level.
    """

    def __init__(self, obj, cap="preference"):
        from .surface import topology_key
        if cap == "preference":
            cap = preview_level()
        proxy = obj.Proxy
        cage, _notes = proxy.build_cage(obj)
        levels = int(obj.Levels)
        self.level = levels if cap is None else min(levels, int(cap))
        self.full = self.level == levels
        key = topology_key(obj, cage)
        # the cage's own points may leave out unused stored points: keep the map
        pm = cage.point_map
        self.kept = None if pm is None or (pm >= 0).all() else np.flatnonzero(pm >= 0)
        self.n_stored = len(obj.CagePoints)
        if self.full and proxy._plan is not None and proxy._cache_key == key:
            plan, tri, nb = proxy._plan, proxy._triangles, proxy._neighbours
            entry = _CACHE.get((key, self.level))
            matrix = entry[3] if entry is not None and entry[0] is plan else None
        else:
            entry = _CACHE.get((key, self.level))
            if entry is None:
                plan = make_subdivider(obj.Scheme).plan(cage, self.level, limit=bool(obj.Limit))
                from . import convert
                result = plan.result
                tri, nb = convert.drop_faces(result.topology, result.triangles(),
                                             convert.fan_neighbours(result.topology),
                                             visible_faces(result))
                matrix = None
            else:
                plan, tri, nb, matrix = entry
        if matrix is None and plan.n_out <= COMPOSE_POINTS:
            matrix = plan.matrix()
        while len(_CACHE) >= _CACHE_SIZE:
            _CACHE.pop(next(iter(_CACHE)))
        _CACHE[(key, self.level)] = (plan, tri, nb, matrix)
        self.plan, self.matrix = plan, matrix
        self.triangles = np.ascontiguousarray(tri, dtype=np.int32)
        self.neighbours = nb
        self._facets = None

    def positions(self, points):
        """(m, 3) surface points for the stored cage points ``points`` ((n, 3), local)."""
        p = np.asarray(points, dtype=float)
        if p.shape != (self.n_stored, 3):
            raise ValueError(f"expected {self.n_stored} cage points, got shape {p.shape}")
        if self.kept is not None:
            p = p[self.kept]
        if self.matrix is not None:
            return csr_apply(self.matrix, p)          # numba: 0.55 x scipy's time, same sums
        return self.plan.positions(p)[0]

    def mesh(self, points):
        """A ``Mesh.Mesh`` of the preview surface: the BMS hand-over a recompute makes, with the
        triangles checked and packed once per drag (only the points are written each time)."""
        from ..core import CageError
        from . import convert
        pos = self.positions(points)
        f32 = pos.astype("<f4")
        if not np.isfinite(f32).all():
            raise CageError("live preview: NaN, infinite or too large surface points")
        if self._facets is None:
            convert.check_mesh_arrays(pos, self.triangles)
            nb = self.neighbours
            if nb is None:
                nb = convert.triangle_neighbours(self.triangles, len(pos))
            self._facets = convert.bms_facets(self.triangles, nb)
        mesh = convert._read_temp(".bms", lambda path: convert.write_bms(
            path, f32, self.triangles, None, facets=self._facets))
        if mesh.CountPoints != len(pos) or mesh.CountFacets != len(self.triangles):
            mesh = convert.mesh_from_arrays(pos, self.triangles, neighbours=self.neighbours)
        return mesh


#: a drag writes only the surface points it moves when they are at most this share of them
PARTIAL_SHARE = 0.2


class DragMesh:
    """The preview meshes of one drag: the cage points ``ids`` of ``points`` (stored, local)
    moved by one delta, as the cage editor's dragger moves them.

    The preview is linear in the cage points (subdivision and limit stencils, sharpness and knot
    values fixed while dragging) and has no constant part, so the surface points for a delta d
    are ``base + w d``, with ``w`` the preview of 1 at the moved points: computed once, with the
    rows it touches. When those are few (at most :data:`PARTIAL_SHARE` of the points: a vertex
    or a face of a large cage) each update writes only them into one ``Mesh.Mesh`` made at the
    first update (the file hand-over of a whole mesh, most of an update's cost at 50k points, is
    then paid once per drag); otherwise each update is a fresh :meth:`LivePreview.mesh`.
    ``placement``: the surface's Placement, given to the meshes."""

    def __init__(self, preview, points, ids, placement=None):
        import FreeCAD
        import Mesh
        self.preview = preview
        self.points = np.array(points, dtype=float)
        self.ids = np.asarray(sorted(set(int(i) for i in ids)), dtype=np.int64)
        self.placement = placement if placement is not None else FreeCAD.Placement()
        self.base = preview.positions(self.points)
        unit = np.zeros_like(self.points)
        unit[self.ids] = 1.0
        w = preview.positions(unit)[:, 0]
        self.rows = np.flatnonzero(w)
        self.weights = w[self.rows]
        self.partial = bool(hasattr(Mesh.Mesh, "setPoint")
                            and len(self.rows) <= PARTIAL_SHARE * len(w))
        m = np.array(self.placement.toMatrix().A, dtype=float).reshape(4, 4)
        self._rot, self._shift = m[:3, :3], m[:3, 3]
        self._mesh = None
        self.updates = 0

    def positions(self, delta):
        """(m, 3) surface points (local) for the moved points shifted by ``delta``."""
        out = self.base.copy()
        out[self.rows] += np.outer(self.weights, np.asarray(delta, dtype=float))
        return out

    def mesh(self, delta):
        """The preview ``Mesh.Mesh`` for ``delta``; with :attr:`partial` the same object each
        time (assign it to the surface's ``Mesh``, which copies it)."""
        import FreeCAD
        from ..core import CageError
        delta = np.asarray(delta, dtype=float).reshape(3)
        self.updates += 1
        if not self.partial:
            pts = self.points.copy()
            pts[self.ids] += delta
            mesh = self.preview.mesh(pts)
            mesh.Placement = self.placement
            return mesh
        if self._mesh is None:
            self._mesh = self.preview.mesh(self.points)
            self._mesh.Placement = self.placement
        new = self.base[self.rows] + np.outer(self.weights, delta)
        world = new @ self._rot.T + self._shift      # Mesh.setPoint takes placed coordinates
        if not np.isfinite(world.astype(np.float32)).all():
            raise CageError("live preview: NaN, infinite or too large surface points")
        mesh, vec = self._mesh, FreeCAD.Vector
        for i, p in zip(self.rows.tolist(), world.tolist()):
            mesh.setPoint(i, vec(*p))
        return mesh
