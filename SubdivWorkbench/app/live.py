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
