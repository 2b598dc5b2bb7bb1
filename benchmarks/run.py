"""Core benchmarks: refinement time, stencil re-application time and peak memory per scheme.

    /usr/bin/python3 benchmarks/run.py [--cage examples/rook.obj] [--levels 5] [--repeat 3]

Each case runs in a fresh child process so its peak memory (ru_maxrss after the first
refinement: the process, the cage and one refinement) is its own. Figures are
printed with the issue's targets; ``bench_opensubdiv.py`` compares with OpenSubdiv's own library in
the same run. Other benchmark modules in this folder
(``bench_*.py`` with a ``run()`` function) are run afterwards unless ``--core-only``.
"""

import argparse
import importlib.util
import json
import os
import resource
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)

TARGETS = {"refine": 0.25, "apply": 0.03, "memory_mb": 400.0}


def measure(cage_path, scheme, levels, repeat, limit):
    """Time one scheme in this process; returns a dict of figures. With ``limit`` only the
    limit refinement is measured, so each process's peak memory is its own case's."""
    import numpy as np

    from SubdivWorkbench.core import Cage, make_subdivider
    cage = Cage.from_file(cage_path)
    sub = make_subdivider(scheme)
    times = []
    out = None
    peak = None
    for _ in range(repeat):
        out = None                                     # one output alive at a time
        t0 = time.perf_counter()
        out = sub.refine(cage, levels, limit=limit)
        times.append(time.perf_counter() - t0)
        if peak is None:                               # the peak of one refinement, from start
            peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    counts = out.n_vertices, out.n_faces
    out = None
    plan = sub.plan(cage, levels, limit=limit)
    moved = cage.points + 0.01 * np.random.default_rng(0).standard_normal(cage.points.shape)
    apply = []
    for _ in range(max(repeat, 5)):
        t0 = time.perf_counter()
        plan.apply(moved)
        apply.append(time.perf_counter() - t0)
    return {"scheme": scheme, "levels": levels, "cage_vertices": cage.n_vertices,
            "cage_faces": cage.n_faces, "vertices": counts[0], "faces": counts[1],
            "time_s": min(times), "apply_s": min(apply), "memory_mb": peak,
            "vertices_per_s": counts[0] / min(times)}


def run_case(cage_path, scheme, levels, repeat, limit=False):
    cmd = [sys.executable, os.path.abspath(__file__), "--case", scheme, "--cage", cage_path,
           "--levels", str(levels), "--repeat", str(repeat)] + (["--limit"] if limit else [])
    res = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    if res.returncode != 0:
        raise RuntimeError(f"{scheme}: {res.stderr.strip()}")
    return json.loads(res.stdout.strip().splitlines()[-1])


def core(args):
    from SubdivWorkbench.core import available_schemes
    schemes = [s for s in available_schemes() if s in ("catmull-clark", "doo-sabin")]
    if args.schemes:
        schemes = args.schemes.split(",")
    print(f"cage {os.path.relpath(args.cage, ROOT)}, level {args.levels}, best of {args.repeat}")
    print(f"{'scheme':16} {'vertices':>9} {'refine s':>9} {'apply s':>8} {'peak MB':>8} "
          f"{'Mvert/s':>8} | {'limit s':>8} {'apply s':>8} {'peak MB':>8}")
    results = {}
    for scheme in schemes:
        r = run_case(args.cage, scheme, args.levels, args.repeat)
        lim = run_case(args.cage, scheme, args.levels, args.repeat, limit=True)
        results[scheme] = r
        print(f"{scheme:16} {r['vertices']:9d} {r['time_s']:9.3f} {r['apply_s']:8.4f} "
              f"{r['memory_mb']:8.0f} {r['vertices_per_s'] / 1e6:8.2f} | {lim['time_s']:8.3f} "
              f"{lim['apply_s']:8.4f} {lim['memory_mb']:8.0f}")
    cc = results.get("catmull-clark")
    if cc:
        print(f"targets (rook, level 5): refine <= {TARGETS['refine']} s -> "
              f"{cc['time_s'] / TARGETS['refine']:.2f} of target; apply <= {TARGETS['apply']} s"
              f" -> {cc['apply_s'] / TARGETS['apply']:.2f}; peak <= {TARGETS['memory_mb']:.0f} MB"
              f" -> {cc['memory_mb'] / TARGETS['memory_mb']:.2f}")
        print("OpenSubdiv's own library, timed in the same run: bench_opensubdiv.py below")
    if cc and "doo-sabin" in results:
        print(f"Doo-Sabin / Catmull-Clark refine time: "
              f"{results['doo-sabin']['time_s'] / cc['time_s']:.2f} (target <= 1.2)")
    return results


def others():
    for name in sorted(os.listdir(HERE)):
        if not (name.startswith("bench_") and name.endswith(".py")):
            continue
        spec = importlib.util.spec_from_file_location(name[:-3], os.path.join(HERE, name))
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        if hasattr(module, "run"):
            print(f"\n== {name} ==")
            module.run()


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cage", default=os.path.join(ROOT, "examples", "rook.obj"))
    p.add_argument("--levels", type=int, default=5)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--schemes", default="")
    p.add_argument("--case", default=None, help=argparse.SUPPRESS)
    p.add_argument("--limit", action="store_true", help=argparse.SUPPRESS)
    p.add_argument("--core-only", action="store_true")
    args = p.parse_args(argv)
    if args.case:
        print(json.dumps(measure(args.cage, args.case, args.levels, args.repeat, args.limit)))
        return 0
    core(args)
    if not args.core_only:
        others()
    return 0


if __name__ == "__main__":
    sys.exit(main())
