"""Loop against Catmull-Clark at the same output size, measured in one run (issue 6: <= 1.2x).

    /usr/bin/python3 benchmarks/bench_loop.py [--cage examples/rook.obj] [--levels 5] [--repeat 5]

Catmull-Clark refines the benchmark cage; Loop refines the same cage fan-triangulated (no added
points), which gives exactly the same number of output points at every level. The two are timed
alternately in this process, best of ``repeat``: ``refine`` (plan + apply, what a recompute costs),
``limit`` (the same with the points pushed to the limit and normals, the FreeCAD feature's
default) and ``apply`` (re-applying the stencils after a point edit).
"""

import argparse
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)

TARGET = 1.2


def _best(fn, repeat):
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def run(cage_path=None, levels=5, repeat=5):
    """Print and return the figures: times of both schemes and the Loop / Catmull-Clark ratios."""
    import numpy as np

    from SubdivWorkbench.core import Cage, make_subdivider

    cage_path = cage_path or os.path.join(ROOT, "examples", "rook.obj")
    quads = Cage.from_file(cage_path)
    tris = Cage(quads.points, quads.triangles())
    cc, loop = make_subdivider("catmull-clark"), make_subdivider("loop")
    assert cc.estimate(quads, levels) == loop.estimate(tris, levels)
    times = {"cc": [], "loop": []}
    limit = {"cc": [], "loop": []}
    counts = {}
    for _ in range(repeat):                           # alternate, so both see the same machine
        for key, sub, cage in (("cc", cc, quads), ("loop", loop, tris)):
            t, out = _best(lambda sub=sub, cage=cage: sub.refine(cage, levels), 1)
            times[key].append(t)
            counts[key] = out.n_vertices
            del out
            t, out = _best(lambda sub=sub, cage=cage: sub.refine(cage, levels, limit=True), 1)
            limit[key].append(t)
            del out
    plans = {"cc": cc.plan(quads, levels), "loop": loop.plan(tris, levels)}
    moved = quads.points + 0.01 * np.random.default_rng(0).standard_normal(quads.points.shape)
    apply = {k: _best(lambda p=p: p.apply(moved), max(repeat, 5))[0] for k, p in plans.items()}
    refine = {k: min(v) for k, v in times.items()}
    limit = {k: min(v) for k, v in limit.items()}
    ratio = refine["loop"] / refine["cc"]
    ratio_limit = limit["loop"] / limit["cc"]
    print(f"cage {os.path.relpath(cage_path, ROOT)}: {quads.n_faces} faces, Loop on its "
          f"{tris.n_faces} triangles; level {levels}, best of {repeat}")
    for key, label in (("cc", "catmull-clark"), ("loop", "loop")):
        print(f"  {label:13s} {counts[key]:9,d} points  refine {refine[key]:.3f} s  "
              f"with limit {limit[key]:.3f} s  apply {apply[key]:.4f} s")
    print(f"  Loop / Catmull-Clark refine time: {ratio:.2f} (target <= {TARGET}); with limit: "
          f"{ratio_limit:.2f}; apply: {apply['loop'] / apply['cc']:.2f}")
    return {"points": counts, "refine_s": refine, "limit_s": limit, "apply_s": apply,
            "ratio": ratio, "ratio_limit": ratio_limit, "target": TARGET}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cage", default=None)
    p.add_argument("--levels", type=int, default=5)
    p.add_argument("--repeat", type=int, default=5)
    a = p.parse_args(argv)
    r = run(a.cage, a.levels, a.repeat)
    return 0 if max(r["ratio"], r["ratio_limit"]) <= TARGET else 1


if __name__ == "__main__":
    sys.exit(main())
