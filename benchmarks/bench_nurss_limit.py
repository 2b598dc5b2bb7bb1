"""Limit evaluation of the non-uniform schemes and Loop against their uniform counterparts, one run.

    /usr/bin/python3 benchmarks/bench_nurss_limit.py [--cage examples/rook.obj] [--levels 5]
                                                      [--repeat 3]

``refine(cage, levels, limit=True)`` (limit points and normals) is timed for each pair in this
process, alternately, best of ``repeat``, wall clock and CPU time of this process (the CPU
figures are the steadier ones on a shared machine). Random knot intervals in [0.5, 2] on every
edge (quadratic NURSS: a different one at each end), as ``bench_nurss.py``. Targets (issue 14):
NURSS cubic with limits <= 3 x Catmull-Clark with limits; quadratic NURSS against Doo-Sabin is
reported with the same bound; Loop's limit against its own refinement is reported.
``benchmarks/run.py`` calls :func:`run`.
"""

import argparse
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)
sys.path.insert(0, HERE)

TARGET = 3.0


def _load():
    try:
        return os.getloadavg()[0]
    except OSError:
        return float("nan")


def run(cage_path=None, levels=5, repeat=3, verbose=True):
    """Time each pair; returns ``{label: {"wall", "cpu", ...}}`` with the ratios."""
    from bench_nurss import _cage, spaced

    from SubdivWorkbench.core import Cage, make_subdivider
    cage_path = cage_path or os.path.join(ROOT, "examples", "rook.obj")
    cage = _cage(cage_path)
    tris = Cage(cage.points, cage.triangles())
    cases = {"catmull-clark": (cage, True), "nurss-cubic": (spaced(cage, False), True),
             "doo-sabin": (cage, True), "nurss-quadratic": (spaced(cage, True), True),
             "loop": (tris, True), "loop refine": (tris, False)}
    subs = {k: make_subdivider(k.split()[0]) for k in cases}
    for k, (c, lim) in cases.items():                 # compiled kernels loaded first
        subs[k].refine(c, 1, limit=lim)
    best = {k: [float("inf"), float("inf")] for k in cases}
    load0 = _load()
    for r in range(repeat):
        order = list(cases) if r % 2 == 0 else list(cases)[::-1]
        for k in order:
            c, lim = cases[k]
            w, p = time.perf_counter(), time.process_time()
            out = subs[k].refine(c, levels, limit=lim)
            w, p = time.perf_counter() - w, time.process_time() - p
            del out
            best[k][0], best[k][1] = min(best[k][0], w), min(best[k][1], p)
    pairs = [("nurss-cubic", "catmull-clark", TARGET), ("nurss-quadratic", "doo-sabin", TARGET),
             ("loop", "loop refine", None)]
    results = {}
    if verbose:
        print(f"cage {os.path.relpath(cage_path, ROOT)}: {cage.n_vertices} points, level {levels},"
              f" best of {repeat}, alternating; load average {load0:.1f} -> {_load():.1f}")
        for k, (w, p) in best.items():
            print(f"  {k:18s} {'with limit' if cases[k][1] else 'refine    '}  wall {w:7.3f} s"
                  f"  CPU {p:7.3f} s")
    for a, b, target in pairs:
        label = f"{a} limit / {b}" + (" limit" if cases[b][1] else "")
        rw, rc = best[a][0] / best[b][0], best[a][1] / best[b][1]
        results[label] = {"wall": rw, "cpu": rc, "target": target}
        if verbose:
            flag = "" if target is None else ("  ok" if rc <= target else f"  ABOVE {target}")
            print(f"  {label:42s} wall {rw:5.2f}  CPU {rc:5.2f}{flag}")
    return results


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cage", default=os.path.join(ROOT, "examples", "rook.obj"))
    p.add_argument("--levels", type=int, default=5)
    p.add_argument("--repeat", type=int, default=3)
    args = p.parse_args(argv)
    run(args.cage, args.levels, args.repeat)
    return 0


if __name__ == "__main__":
    sys.exit(main())
