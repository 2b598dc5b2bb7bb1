"""The subdivider interface (thesis 4.2.3): every scheme refines a :class:`Cage` the same way.

A scheme implements :meth:`Subdivider.step` (one level: its sparse :class:`Step` and the child
cage without points) and :meth:`Subdivider.limit_masks`; planning, refining, stencils and the
output-size guard live here once.
"""

from ..cage import Cage
from ..errors import CageError
from ..stencils import Plan
from ._true_limit import exact_limit_masks

#: Refusal threshold for the number of output points (estimated before anything is allocated).
OUTPUT_LIMIT = {"points": 30_000_000}


def set_output_limit(points):
    """Change the largest number of output points a refinement may produce."""
    OUTPUT_LIMIT["points"] = int(points)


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
    def estimate(self, cage, levels):
        """Number of output points after ``levels`` levels, without refining."""
        t = cage.topology
        counts = (t.n_vertices, t.n_edges, t.n_faces, t.n_halfedges,
                  int(t.boundary_edge_mask.sum()))
        for _ in range(levels):
            counts = self.grow(*counts)
        return int(counts[0])

    def _guard(self, cage, levels):
        if not isinstance(cage, Cage):
            raise CageError(f"expected a Cage, got {type(cage).__name__}")
        levels = int(levels)
        if levels < 0:
            raise CageError(f"levels must be >= 0, got {levels}")
        self.check(cage)
        n = self.estimate(cage, levels)
        if n > OUTPUT_LIMIT["points"]:
            raise CageError(f"output size: {levels} levels of {self.name} would make {n:,} points, "
                            f"above the limit of {OUTPUT_LIMIT['points']:,} (set_output_limit)")
        return levels

    def plan(self, cage, levels, limit=False, progress=None):
        """A :class:`Plan` for ``levels`` levels (and the limit projection)."""
        levels = self._guard(cage, levels)
        steps = []
        current = cage
        for k in range(levels):
            step, current = self.step(current)
            steps.append(step)
            if progress is not None:
                progress(k + 1, levels)
        masks = None
        if limit:
            # true limits where semi-sharpness has not decayed yet (local refinement there)
            masks = exact_limit_masks(self, current, self.limit_masks(current))
        return Plan(steps, current, masks, n_in=cage.n_vertices)

    def refine(self, cage, levels, limit=False, progress=None):
        """The cage after ``levels`` levels (points on the limit surface with ``limit``)."""
        plan = self.plan(cage, levels, limit=limit, progress=progress)
        return plan.output(cage.points)

    def stencils(self, cage, levels, limit=False):
        """The composed sparse matrix of all levels (rows: output points, columns: cage points)."""
        return self.plan(cage, levels, limit=limit).matrix()

    def __repr__(self):
        return f"<Subdivider {self.name}>"
