"""NURSS vs its uniform counterpart: refinement time on the benchmark cage at level 5.

    /usr/bin/python3 benchmarks/bench_nurss.py [--cage examples/rook.obj] [--levels 5] [--repeat 5]

Every edge carries a non-uniform spacing (random in [0.5, 2]; quadratic NURSS a different one at
each end). The schemes of a pair are timed alternately in one process and the best run of each
is kept, so load on the machine affects both alike. Target (issue 3): each ratio <= 1.5
(the thesis' C++ gives 3.86 s / 3.70 s = 1.04 for cubic NURSS / Catmull-Clark, table 5.5).
``benchmarks/run.py`` calls :func:`run`.
"""

import argparse
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)

PAIRS = [("catmull-clark", "nurss-cubic", {}), ("doo-sabin", "nurss-quadratic", {}),
         ("doo-sabin", "nurss-quadratic", {"knot_update": "average"})]
TARGET = 1.5


def _cage(path):
    from SubdivWorkbench.core import Cage
    if os.path.exists(path):
        return Cage.from_file(path)
    # fallback: a torus of 24 x 16 quads (384 faces)
    nu, nv = 24, 16
    u, v = np.meshgrid(2 * np.pi * np.arange(nu) / nu, 2 * np.pi * np.arange(nv) / nv,
                       indexing="ij")
    pts = np.stack([(3 + np.cos(v)) * np.cos(u), (3 + np.cos(v)) * np.sin(u), np.sin(v)],
                   -1).reshape(-1, 3)
    idx = lambda i, j: (i % nu) * nv + (j % nv)  # noqa: E731
    faces = [(idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1))
             for i in range(nu) for j in range(nv)]
    return Cage(pts, faces)


def spaced(cage, directed, seed=0):
    """The cage with a random spacing on every edge (both ends equal unless ``directed``)."""
    from SubdivWorkbench.core import Cage
    rng = np.random.default_rng(seed)
    K = rng.uniform(0.5, 2.0, (cage.n_edges, 2))
    if not directed:
        K[:, 1] = K[:, 0]
    return Cage.from_topology(cage.points, cage.topology, edge_knots=K,
                              boundary=cage.boundary)


def run(cage_path=None, levels=5, repeat=5, verbose=True):
    """Time every pair; returns ``{nurss name: {"uniform_s", "nurss_s", "ratio", ...}}``."""
    from SubdivWorkbench.core import make_subdivider
    cage_path = cage_path or os.path.join(ROOT, "examples", "rook.obj")
    cage = _cage(cage_path)
    results = {}
    if verbose:
        print(f"cage {os.path.relpath(cage_path, ROOT)}: {cage.n_vertices} vertices, "
              f"{cage.n_faces} faces; level {levels}, best of {repeat}, alternating")
        print(f"{'scheme':34s} {'points':>9s} {'time s':>8s} {'uniform s':>10s} {'ratio':>6s}")
    for uniform, nurss, opts in PAIRS:
        subs = {uniform: make_subdivider(uniform), nurss: make_subdivider(nurss, **opts)}
        cages = {uniform: cage, nurss: spaced(cage, directed=nurss == "nurss-quadratic")}
        best = {uniform: np.inf, nurss: np.inf}
        n_out = 0
        for r in range(repeat):
            for name in ((uniform, nurss) if r % 2 == 0 else (nurss, uniform)):
                t0 = time.perf_counter()
                out = subs[name].refine(cages[name], levels)
                best[name] = min(best[name], time.perf_counter() - t0)
                n_out = out.n_vertices
                del out
        label = nurss + (f" ({opts['knot_update']})" if opts else "")
        ratio = best[nurss] / best[uniform]
        results[label] = {"uniform": uniform, "uniform_s": best[uniform], "nurss_s": best[nurss],
                          "ratio": ratio, "points": n_out, "target": TARGET}
        if verbose:
            flag = "ok" if ratio <= TARGET else f"ABOVE target {TARGET}"
            print(f"{label:34s} {n_out:9d} {best[nurss]:8.3f} {best[uniform]:10.3f} "
                  f"{ratio:6.2f}  vs {uniform}: {flag}")
    return results


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cage", default=os.path.join(ROOT, "examples", "rook.obj"))
    p.add_argument("--levels", type=int, default=5)
    p.add_argument("--repeat", type=int, default=5)
    args = p.parse_args(argv)
    run(args.cage, args.levels, args.repeat)
    return 0


if __name__ == "__main__":
    sys.exit(main())
