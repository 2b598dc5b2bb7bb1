"""Catmull-Clark against OpenSubdiv's own library (libosdCPU 3.5), in the same run, and issue 14's
targets as ratios.

    /usr/bin/python3 benchmarks/bench_opensubdiv.py [--levels 5] [--repeat 5] [--rounds 2]

Two cages: the rook (``examples/rook.obj``, 776 points, level 5) and a large cage (the rook after
two levels, 12k points, refined 3 more levels: the same 792k output points from 16x the
columns). OpenSubdiv runs as a small C++ program (``benchmarks/osd/osd_bench.cpp``, built with
``g++ -O2 ... -losdCPU`` into a per-user cache folder on first use; Debian ``libosd-dev``). Its
figures and ours alternate in rounds of child processes; each side keeps its best, so load on the
shared machine affects both alike.

Compared: topology refine + interpolate (ours: ``refine``), limit evaluation (ours: ``refine``
with ``limit=True``: positions and normals; OpenSubdiv: refine + interpolate +
``PrimvarRefiner::Limit`` with both tangents), stencil evaluation after a point edit (ours:
``Plan.apply``, level by level, double; OpenSubdiv: its composed stencil table by
``Osd::CpuEvaluator::EvalStencils`` in float, and ``StencilTable::UpdateValues`` in double).
Also printed, from our side only: Doo-Sabin limit / refine, NURSS cubic with random knots and
limits / Catmull-Clark with limits, the numba kernels' one-time compile and warm-cache start,
Catmull-Clark refine's time per output point at level 7 over level 5 (12.7M and 792k points,
CPU time) and its peak memory per output point (tracemalloc).
"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)

SOURCE = os.path.join(HERE, "osd", "osd_bench.cpp")
TARGETS = {"refine / OpenSubdiv refine+interpolate": 0.5,
           "re-apply / OpenSubdiv stencils (float)": 1.0,
           "CC limit / CC refine": 1.5,
           "DS limit / DS refine": 2.0,
           "NURSS cubic limit (random knots) / CC limit": 3.0,
           "CC level 7 / level 5 time per point": 1.2}


def osd_program():
    """Path of the built OpenSubdiv benchmark, or None (with the reason printed)."""
    if shutil.which("g++") is None:
        print("OpenSubdiv comparison skipped: no g++")
        return None
    cache = os.path.join(os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"),
                         "subdivworkbench")
    os.makedirs(cache, exist_ok=True)
    exe = os.path.join(cache, "osd_bench")
    if not os.path.exists(exe) or os.path.getmtime(exe) < os.path.getmtime(SOURCE):
        res = subprocess.run(["g++", "-O2", "-o", exe, SOURCE, "-losdCPU"], capture_output=True,
                             text=True)
        if res.returncode:
            print("OpenSubdiv comparison skipped: building osd_bench failed (is libosd-dev "
                  "installed?)\n" + res.stderr[-800:])
            return None
    return exe


def cage_text(cage, levels, repeat):
    lines = [f"{levels} {repeat} {cage.n_vertices} {cage.n_faces}"]
    lines += [f"{x!r} {y!r} {z!r}" for x, y, z in cage.points.tolist()]
    lines += [f"{len(f)} " + " ".join(map(str, f)) for f in cage.faces]
    return "\n".join(lines) + "\n"


def make_cages():
    from SubdivWorkbench.core import Cage, subdivide
    rook = Cage.from_file(os.path.join(ROOT, "examples", "rook.obj"))
    big = subdivide(rook, "catmull-clark", 2)
    big = Cage(big.points, big.faces)
    return {"rook": rook, "large": big}


def ours(cage_name, levels, repeat):
    """Our figures for one cage, in a child process (best of ``repeat``)."""
    code = ("import sys, json; sys.path.insert(0, %r); sys.path.insert(0, %r)\n"
            "import bench_opensubdiv as b\n"
            "print(json.dumps(b._ours_here(%r, %d, %d)))" % (ROOT, HERE, cage_name, levels, repeat))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    if out.returncode:
        raise RuntimeError(out.stderr[-2000:])
    return json.loads(out.stdout.strip().splitlines()[-1])


def _best(fn, repeat, clock=time.perf_counter):
    best = float("inf")
    for _ in range(repeat):
        t0 = clock()
        out = fn()
        best = min(best, clock() - t0)
        del out
    return best


def _ours_here(cage_name, levels, repeat):
    import numpy as np

    from SubdivWorkbench.core import make_subdivider
    from SubdivWorkbench.core.stencils import csr_apply
    cage = make_cages()[cage_name]
    cc = make_subdivider("catmull-clark")
    cc.refine(cage, 1, limit=True)                   # kernels loaded (or compiled) first
    res = {"refine": _best(lambda: cc.refine(cage, levels), repeat),
           "limit": _best(lambda: cc.refine(cage, levels, limit=True), repeat)}
    plan = cc.plan(cage, levels)
    moved = cage.points + 0.01 * np.random.default_rng(0).standard_normal(cage.points.shape)
    res["apply"] = _best(lambda: plan.apply(moved), max(repeat, 5))
    S = plan.matrix()
    res["apply_composed"] = _best(lambda: csr_apply(S, moved), max(repeat, 5))
    res["points"] = plan.n_out
    if cage_name == "rook":
        sys.path.insert(0, HERE)
        from bench_nurss import spaced
        ds = make_subdivider("doo-sabin")
        res["ds_refine"] = _best(lambda: ds.refine(cage, levels), repeat)
        res["ds_limit"] = _best(lambda: ds.refine(cage, levels, limit=True), repeat)
        nc = make_subdivider("nurss-cubic")
        knots = spaced(cage, directed=False)
        res["nurss_limit"] = _best(lambda: nc.refine(knots, levels, limit=True),
                                   max(1, repeat // 2))
    return res


def compile_times():
    """numba's one-time compile (empty cache) and a fresh process's first refinement with a warm
    cache (seconds, the process's own import time left out)."""
    code = ("import sys, time, json; sys.path.insert(0, %r)\n"
            "from SubdivWorkbench.core import Cage, subdivide\n"
            "import numpy as np\n"
            "c = Cage.from_file(%r)\n"
            "t = time.perf_counter(); subdivide(c, 'catmull-clark', 2, limit=True)\n"
            "print(json.dumps(time.perf_counter() - t))"
            % (ROOT, os.path.join(ROOT, "examples", "rook.obj")))
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, SUBDIV_NUMBA_CACHE_DIR=tmp)
        runs = []
        for _ in range(2):
            out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                                 env=env, check=True)
            runs.append(json.loads(out.stdout.strip().splitlines()[-1]))
    return runs[0], runs[1]


def scaling_and_memory(repeat=3):
    """Catmull-Clark refine of the rook in a child process: time per output point at level 7
    over level 5 (best of ``repeat`` / 2; the process's CPU time, as the other jobs on a shared
    machine stretch a 1-3 s level 7 more than wall-clock comparisons can absorb), and the peak
    memory (tracemalloc) per output point at level 5, refine and with the limit."""
    code = ("import sys, json; sys.path.insert(0, %r); sys.path.insert(0, %r)\n"
            "import bench_opensubdiv as b\n"
            "print(json.dumps(b._scaling_here(%d)))" % (ROOT, HERE, repeat))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    if out.returncode:
        raise RuntimeError(out.stderr[-2000:])
    return json.loads(out.stdout.strip().splitlines()[-1])


def _scaling_here(repeat):
    import tracemalloc

    from SubdivWorkbench.core import make_subdivider
    rook = make_cages()["rook"]
    cc = make_subdivider("catmull-clark")
    cc.refine(rook, 1, limit=True)
    res = {}
    for lv, rep in ((5, repeat), (7, max(1, repeat // 2))):
        n = cc.estimate(rook, lv)
        res[f"ns_per_point_{lv}"] = _best(lambda: cc.refine(rook, lv), rep,
                                          clock=time.process_time) / n * 1e9
    for limit in (False, True):
        tracemalloc.start()
        out = cc.refine(rook, 5, limit=limit)
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        res["bytes_per_point" + ("_limit" if limit else "")] = peak / out.n_vertices
        del out
    return res


def run(levels=5, repeat=5, rounds=2, verbose=True):
    cages = make_cages()
    exe = osd_program()
    results = {}
    for name, cage in cages.items():
        lv = levels if name == "rook" else levels - 2
        best_ours, best_osd = {}, {}
        for _ in range(rounds):
            mine = ours(name, lv, repeat)
            for k, v in mine.items():
                best_ours[k] = min(best_ours.get(k, float("inf")), v)
            if exe:
                out = subprocess.run([exe], input=cage_text(cage, lv, repeat),
                                     capture_output=True, text=True, check=True)
                theirs = json.loads(out.stdout)
                for k, v in theirs.items():
                    best_osd[k] = min(best_osd.get(k, float("inf")), v)
        results[name] = (best_ours, best_osd)
        if verbose:
            o, s = best_ours, best_osd
            print(f"\n{name}: {cage.n_vertices} cage points, {lv} levels -> {o['points']:,} points;"
                  f" best of {repeat} x {rounds} rounds (seconds)")
            print(f"  refine                 ours {o['refine']:.4f}" + (
                f"   OpenSubdiv refine+interpolate {s['refine_interpolate']:.4f}"
                f"  ratio {o['refine'] / s['refine_interpolate']:.2f}" if s else ""))
            if s:
                osd_limit = s["refine_interpolate"] - s["interpolate"] + s["limit"]
                print(f"  limit (points+normals) ours {o['limit']:.4f}   OpenSubdiv refine+"
                      f"interpolate+Limit {osd_limit:.4f}  ratio {o['limit'] / osd_limit:.2f}")
            print(f"  re-apply after an edit ours {o['apply']:.4f} (composed matrix "
                  f"{o['apply_composed']:.4f})" + (
                      f"   OpenSubdiv stencils float {s['stencils_float']:.4f} double "
                      f"{s['stencils_double']:.4f}  ratio {o['apply'] / s['stencils_float']:.2f}"
                      f" / {o['apply'] / s['stencils_double']:.2f}" if s else ""))
    o, s = results["rook"]
    ratios = {"CC limit / CC refine": o["limit"] / o["refine"],
              "DS limit / DS refine": o["ds_limit"] / o["ds_refine"],
              "NURSS cubic limit (random knots) / CC limit": o["nurss_limit"] / o["limit"]}
    if s:
        ratios["refine / OpenSubdiv refine+interpolate"] = o["refine"] / s["refine_interpolate"]
        ratios["re-apply / OpenSubdiv stencils (float)"] = o["apply"] / s["stencils_float"]
    compile_s, warm_s = compile_times()
    scale = scaling_and_memory()
    ratios["CC level 7 / level 5 time per point"] = scale["ns_per_point_7"] / \
        scale["ns_per_point_5"]
    if verbose:
        print("\ntargets (rook, level 5):")
        for k, target in TARGETS.items():
            if k in ratios:
                flag = "ok" if ratios[k] <= target else "ABOVE target"
                print(f"  {k:46s} {ratios[k]:6.2f}  (<= {target})  {flag}")
        print(f"  numba: first refinement in a fresh process {compile_s:.2f} s with an empty "
              f"cache (one-time compile), {warm_s:.2f} s with a warm cache (<= 0.5)")
        print(f"  CC refine peak memory per output point (tracemalloc, level 5): "
              f"{scale['bytes_per_point']:.0f} bytes (<= 120), with the limit "
              f"{scale['bytes_per_point_limit']:.0f}")
    return {"results": results, "ratios": ratios, "compile_s": compile_s, "warm_s": warm_s,
            "scaling": scale}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--levels", type=int, default=5)
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--rounds", type=int, default=2)
    args = p.parse_args(argv)
    run(args.levels, args.repeat, args.rounds)
    return 0


if __name__ == "__main__":
    sys.exit(main())
