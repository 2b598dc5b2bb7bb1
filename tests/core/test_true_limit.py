"""True limit points and normals where semi-sharpness has not decayed at the requested level
(issue 15, item 4): against a deep refinement, after which every sharpness has decayed and the
limit masks are exact; the masks of the current rule alone (OpenSubdiv's limit) are far off."""

import numpy as np
import pytest

from SubdivWorkbench.core import Cage, make_subdivider
from SubdivWorkbench.core.schemes._true_limit import undecayed_vertices
from tests.core.shapes import mixed_cage

SHARP = {(0, 1): 3.3, (1, 2): 3.3, (2, 3): 1.2, (5, 6): 0.5, (0, 5): 2.0}


def cage_for(scheme):
    P, F = mixed_cage()
    if scheme == "loop":
        F = [(f[0], f[k], f[k + 1]) for f in F for k in range(1, len(f) - 1)]
    return Cage(P, F, sharpness=SHARP, corner_sharpness={7: 1.7})


def angle(a, b):
    """Largest angle (degrees) between unit normals, from the cross product (no arccos rounding)."""
    return float(np.degrees(np.arcsin(np.clip(np.linalg.norm(np.cross(a, b), axis=1), 0, 1))).max())


@pytest.mark.parametrize("scheme", ["catmull-clark", "loop"])
@pytest.mark.parametrize("level", [0, 1, 2])
def test_limit_where_sharpness_has_not_decayed_is_the_deep_limit(scheme, level):
    sub = make_subdivider(scheme)
    cage = cage_for(scheme)
    size = cage.bounding_size()
    out = sub.refine(cage, level, limit=True)
    n = out.n_vertices
    live = undecayed_vertices(sub.refine(cage, level))
    assert len(live) >= 4
    deep = sub.refine(cage, level + 5, limit=True)        # vertices first: ours are deep's 0..n-1
    assert np.abs(out.points - deep.points[:n]).max() < 1e-13 * size
    assert angle(out.normals, deep.normals[:n]) < 1e-8
    # the masks of the current rule are not the limit there (the test can fail)
    plan = sub.plan(cage, level)
    raw = sub.limit_masks(plan.result)[0] @ plan.output(cage.points).points
    assert np.abs(raw - deep.points[:n])[live].max() > 1e-3 * size
    # the stencil matrix is the same limit
    M = sub.stencils(cage, level, limit=True)
    assert np.abs(M @ cage.points - out.points).max() < 1e-13 * size


def test_decayed_cages_keep_their_masks():
    sub = make_subdivider("catmull-clark")
    P, F = mixed_cage()
    cage = Cage(P, F, sharpness={(0, 1): 0.6, (1, 2): float("inf")})
    out = sub.refine(cage, 1)
    assert not len(undecayed_vertices(out))
    plan = sub.plan(cage, 1, limit=True)
    L = sub.limit_masks(plan.result)[0]
    assert abs(plan.limit[0] - L).max() == 0
