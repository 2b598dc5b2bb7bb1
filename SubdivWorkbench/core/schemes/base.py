"""The subdivider interface (thesis 4.2.3): every scheme refines a :class:`Cage` the same way.

A scheme implements :meth:`Subdivider.step` (one level: its sparse :class:`Step` and the child
cage without points) and :meth:`Subdivider.limit_masks`; planning, refining, stencils and the
output-size guard live here once.
"""

import math
import numbers
import os

import numpy as np

from ..cage import Cage
from ..errors import CageError
from ..stencils import Plan
from ._true_limit import exact_limit_masks


def _default_bytes():
    """8 GiB, or half the machine's memory where that is less; ``SUBDIV_MAX_BYTES`` wins."""
    try:
        total = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        total = 16 * 1024 ** 3
    value = min(8 * 1024 ** 3, total // 2)
    try:
        env = int(float(os.environ.get("SUBDIV_MAX_BYTES", value)))
    except (ValueError, OverflowError):
        env = value
    return env if env > 0 else value


#: Refusal thresholds, checked before anything is allocated: output points, and the memory
#: (bytes) a refinement is estimated to need on the path it takes (:meth:`Subdivider.memory`).
#: Raise them with :func:`set_output_limit` (or ``SUBDIV_MAX_BYTES`` in the environment).
OUTPUT_LIMIT = {"points": 30_000_000, "bytes": _default_bytes(), "slow_ring": 600}

#: schemes whose limit masks take time cubic in the largest valence / face size (an eigen
#: decomposition per ring): above ``OUTPUT_LIMIT["slow_ring"]`` they are refused, not run for
#: minutes (nurss-cubic: about 5 s at 500, 30 s at 1000 here)
CUBIC_TIME_LIMIT_MASKS = ("nurss-cubic",)

#: levels beyond this are refused outright (every scheme at least doubles the points a level)
MAX_LEVELS = 64

#: memory model (bytes), measured peaks with a margin: per output point without and with the
#: limit masks, and per m**2 (m: largest face size or valence; the rules and limit masks of a
#: face or vertex ring are dense blocks) without and with the limit masks
MEMORY_MODEL = {
    "catmull-clark": (350, 1300, 0, 200),
    "nurss-cubic": (450, 2600, 0, 350),
    "doo-sabin": (350, 2000, 80, 300),
    "nurss-quadratic": (400, 1800, 90, 200),
    "loop": (400, 1300, 0, 40),
}
_DEFAULT_MODEL = (450, 2600, 100, 350)

#: knot intervals whose ratio is beyond this cannot be divided reliably in float64
KNOT_SPAN = 1e60


def set_output_limit(points=None, bytes=None, slow_ring=None):
    """Change the largest number of output points, the memory (bytes) a refinement may use,
    and/or the largest ring of the limit masks that take cubic time; returns the previous
    ``(points, bytes, slow_ring)``."""
    old = (OUTPUT_LIMIT["points"], OUTPUT_LIMIT["bytes"], OUTPUT_LIMIT["slow_ring"])
    for key, value in (("points", points), ("bytes", bytes), ("slow_ring", slow_ring)):
        if value is None:
            continue
        if isinstance(value, bool) or not isinstance(value, numbers.Real) \
                or not value > 0 or not math.isfinite(value):
            raise CageError(f"the output limit ({key}) must be a positive number, got {value!r}")
        OUTPUT_LIMIT[key] = int(value)
    return old


def check_levels(levels, maximum=MAX_LEVELS, what="levels"):
    """``levels`` as an int in 0..maximum; :class:`CageError` for anything else (None, text,
    booleans, NaN, inf, 2.9)."""
    if isinstance(levels, (bool, np.bool_)) or not isinstance(levels, (numbers.Real, np.number)):
        raise CageError(f"{what} must be a whole number, got {levels!r}")
    if isinstance(levels, (numbers.Integral, np.integer)):
        value = int(levels)
    else:
        f = float(levels)
        if not math.isfinite(f) or f != math.floor(f):
            raise CageError(f"{what} must be a whole number, got {levels!r}")
        value = int(f)
    if value < 0:
        raise CageError(f"{what} must be >= 0, got {value}")
    if value > maximum:
        raise CageError(f"{what} {value} is above the maximum of {maximum}")
    return value


class Subdivider:
    """Base class of the schemes. Subclasses set ``name`` and implement ``step``."""

    name = None
    #: the cage shape after one level: counts (vertices, edges, faces, half-edges, boundary edges)
    #: -> counts; used to refuse oversized requests before allocating
    def grow(self, v, e, f, h, b):
        raise NotImplementedError

    def __init__(self, **options):
        if options:
            raise CageError(f"{self.name}: unknown options {sorted(options)}")

    def check(self, cage):
        """Scheme-specific checks of a cage (raise :class:`CageError`)."""

    def step(self, cage):
        """One level: ``(Step, child Cage with points None)``."""
        raise NotImplementedError

    def limit_masks(self, cage):
        """``(L, T1, T2)`` sparse matrices on this cage's points: limit positions, tangents."""
        raise NotImplementedError

    # ---- shared machinery -------------------------------------------------------------------
    #: estimates stop growing here (exact below; above, a lower bound far beyond any limit)
    ESTIMATE_CAP = 2 ** 62

    def estimate(self, cage, levels):
        """Number of output points after ``levels`` levels, without refining: exact up to
        :attr:`ESTIMATE_CAP`, and at most that many grow steps however large ``levels`` is (the
        counts at least double a level), so huge requests are answered at once."""
        levels = check_levels(levels, maximum=10 ** 18)
        t = cage.topology
        counts = (t.n_vertices, t.n_edges, t.n_faces, t.n_halfedges,
                  int(t.boundary_edge_mask.sum()))
        for _ in range(levels):
            counts = self.grow(*counts)
            if counts[0] > self.ESTIMATE_CAP:
                break
        return int(counts[0])

    def memory(self, cage, levels, limit=False):
        """Estimated peak memory (bytes) of :meth:`refine` on the path it takes: per output
        point (limit masks cost more) plus the dense per-face / per-ring blocks of the largest
        face or valence (:data:`MEMORY_MODEL`)."""
        per_point, per_point_limit, dense, dense_limit = MEMORY_MODEL.get(self.name,
                                                                          _DEFAULT_MODEL)
        n = self.estimate(cage, levels)
        t = cage.topology
        m = max(int(t.face_sizes.max(initial=0)), int(t.valence.max(initial=0)))
        return n * (per_point_limit if limit else per_point) \
            + m * m * (dense_limit if limit else dense)

    def guard(self, cage, levels, limit=False):
        """Refuse (:class:`CageError`) a request above the output limits, before any work;
        returns ``levels`` as an int."""
        return self._guard(cage, levels, limit)

    def _guard(self, cage, levels, limit=False):
        if not isinstance(cage, Cage):
            raise CageError(f"expected a Cage, got {type(cage).__name__}")
        levels = check_levels(levels)
        self.check(cage)
        n = self.estimate(cage, levels)
        if n > OUTPUT_LIMIT["points"]:
            shown = f"{n:,}" if n <= self.ESTIMATE_CAP else f"more than {self.ESTIMATE_CAP:.1e}"
            raise CageError(f"output size: {levels} levels of {self.name} would make {shown} "
                            f"points, above the limit of {OUTPUT_LIMIT['points']:,} "
                            f"(core.set_output_limit(points=...))")
        t = cage.topology
        m = max(int(t.face_sizes.max(initial=0)), int(t.valence.max(initial=0)))
        if limit and self.name in CUBIC_TIME_LIMIT_MASKS and m > OUTPUT_LIMIT["slow_ring"]:
            raise CageError(f"output size: the {self.name} limit masks of a face or vertex of "
                            f"{m} edges take time cubic in it; above "
                            f"{OUTPUT_LIMIT['slow_ring']} they are refused (drop the limit, or "
                            f"core.set_output_limit(slow_ring=...))")
        need = self.memory(cage, levels, limit)
        if need > OUTPUT_LIMIT["bytes"]:
            raise CageError(f"output size: {levels} levels of {self.name}"
                            f"{' with the limit' if limit else ''} would need about "
                            f"{need / 2 ** 30:,.1f} GiB ({n:,} points, largest face or valence "
                            f"{m}), above the memory limit of "
                            f"{OUTPUT_LIMIT['bytes'] / 2 ** 30:,.1f} GiB "
                            f"(core.set_output_limit(bytes=...) or SUBDIV_MAX_BYTES)")
        return levels

    def limit_operator(self, cage):
        """What :class:`Plan` applies for the limit: the ``(L, T1, T2)`` of :meth:`limit_masks`,
        or an object with ``apply(points, normals=True) -> (positions, normals)`` and
        ``matrices()`` (the same masks as sparse matrices), for a scheme that applies its masks
        without building them."""
        return self.limit_masks(cage)

    def plan(self, cage, levels, limit=False, progress=None):
        """A :class:`Plan` for ``levels`` levels (and the limit projection)."""
        steps = []
        current, masks = self._levels(cage, levels, limit, progress, steps.append)
        return Plan(steps, current, masks, n_in=cage.n_vertices)

    def refine(self, cage, levels, limit=False, progress=None, vertex_order="core"):
        """The cage after ``levels`` levels (points on the limit surface with ``limit``).

        Each level's :class:`Step` is applied as soon as it is made and then dropped (a
        :meth:`plan` keeps them all), so the memory in use is about one level's.
        ``vertex_order="opensubdiv"`` numbers the output's vertices and faces (and the corners of
        each face) as OpenSubdiv's ``Far::TopologyRefiner`` does (Catmull-Clark and Loop;
        :mod:`..osd_order`), so per-vertex data can be exchanged with it index by index."""
        if vertex_order not in ("core", "opensubdiv"):
            raise CageError(f"vertex_order must be 'core' or 'opensubdiv', got {vertex_order!r}")
        if vertex_order == "opensubdiv":
            from ..osd_order import SCHEMES
            if self.name not in SCHEMES:
                raise CageError(f"vertex_order='opensubdiv': OpenSubdiv has no {self.name!r} "
                                f"scheme ({', '.join(SCHEMES)})")
        points = [np.asarray(cage.points, dtype=float)]

        def apply(step):
            points[0] = step.apply(points[0])

        current, masks = self._levels(cage, levels, limit, progress, apply)
        out = Plan([], current, masks, n_in=len(points[0])).output(points[0])
        if vertex_order == "opensubdiv":
            from ..osd_order import reorder
            out = reorder(cage, out, self.name, check_levels(levels))
        return out

    def _levels(self, cage, levels, limit, progress, take):
        """Guarded refinement: each level's :class:`Step` given to ``take``; returns the last
        level (points None) and its limit masks (:meth:`limit_operator`) or None."""
        levels = self._guard(cage, levels, bool(limit))
        scaled, exponent = _normalised_knots(cage)
        current = scaled
        try:
            for k in range(levels):
                step, current = self.step(current)
                take(step)
                del step
                if progress is not None:
                    progress(k + 1, levels)
            masks = None
            if limit:
                masks = self.limit_operator(current)
                if current._edge_sharpness is not None or current._vertex_sharpness is not None:
                    # true limits where semi-sharpness has not decayed yet (local refinement)
                    masks = exact_limit_masks(self, current, masks)
        except np.linalg.LinAlgError as exc:
            raise CageError(f"{self.name}: the limit masks cannot be computed for this cage "
                            f"({exc}); check for extreme coordinates or knot intervals") from None
        except MemoryError:
            raise CageError(f"{self.name}: out of memory refining this cage ({levels} levels"
                            f"{', limit' if limit else ''}); lower the levels, or the memory "
                            f"limit (core.set_output_limit(bytes=...)) to refuse such requests "
                            f"up front") from None
        if exponent:
            _scale_knots(current, exponent)
        return current, masks

    def stencils(self, cage, levels, limit=False):
        """The composed sparse matrix of all levels (rows: output points, columns: cage points)."""
        return self.plan(cage, levels, limit=limit).matrix()

    def __repr__(self):
        return f"<Subdivider {self.name}>"


def _normalised_knots(cage):
    """``(cage, e)``: the rules take ratios of knot intervals, so a cage whose intervals are all
    multiplied by ``2**-e`` (exact) refines to the same points. ``e`` puts the largest interval
    in [1, 2), which makes 1e-310 or 1e200 intervals as good as 1; intervals spanning more than
    :data:`KNOT_SPAN` are refused (their ratios underflow)."""
    k = cage._edge_knots
    set_k = k[~np.isnan(k)] if k is not None else np.zeros(0)
    used = set_k if (k is not None and not np.isnan(k).any()) else \
        np.concatenate([set_k, [cage.default_knot]])
    positive = used[used > 0]
    if len(positive) == 0:
        return cage, 0
    hi, lo = float(positive.max()), float(positive.min())
    if math.log10(hi) - math.log10(lo) > math.log10(KNOT_SPAN):
        raise CageError(f"knot intervals span from {lo:.3g} to {hi:.3g}, more than "
                        f"{KNOT_SPAN:.0e}: their ratios cannot be taken in float64; use "
                        f"0 for a crease, or intervals closer together")
    e = math.frexp(hi)[1] - 1
    if e == 0:
        return cage, 0
    out = Cage.from_topology(cage.points, cage.topology, **cage._attributes())
    out.point_map = cage.point_map
    out.normals = cage.normals
    _scale_knots(out, -e)
    return out, e


def _scale_knots(cage, e):
    """Multiply every knot interval of ``cage`` (and its default) by ``2**e``, exactly."""
    if cage._edge_knots is not None:
        cage._edge_knots = np.ldexp(cage._edge_knots, e)
    cage.default_knot = float(np.ldexp(cage.default_knot, e))
