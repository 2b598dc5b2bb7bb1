"""The SubdivWorkbench demo (``make demo``).

For every example cage and every scheme that accepts it: refine 3 levels onto the limit surface,
write ``out/<cage>-<scheme>.obj`` and one shaded picture per cage (``out/<cage>.png``), then run
the FreeCAD step if the workbench has one, the B-rep step (STEP files under ``out/brep/``), the
NURSS figures (``out/nurss/``), and print a summary table. Loop runs on quad cages too, on their
fan triangulation, so every cage gets every scheme.

    /usr/bin/python3 examples/demo.py [--levels 3] [--outdir out] [--cages rook,cube]
                                      [--schemes catmull-clark] [--readme] [--skip STEP]

The work is a list of steps (:data:`STEPS`), each ``step(ctx)`` with ``ctx`` a :class:`Context`;
append to it (or call :func:`add_step`) to add work. ``--readme`` also writes the README picture
``resources/readme/overview.png``.
"""

import argparse
import importlib
import importlib.util
import os
import sys
import time
from dataclasses import dataclass, field

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)

from SubdivWorkbench.core import Cage, CageError, available_schemes, make_subdivider  # noqa: E402

#: the cages of ``examples/``, in the order the demo shows them
CAGES = ["cube", "crease_cube", "torus", "cross", "grid_open", "tri_blob", "bracket", "rook"]
README_PICTURE = os.path.join(ROOT, "resources", "readme", "overview.png")


@dataclass
class Row:
    cage: str
    scheme: str
    cage_counts: tuple
    out_counts: tuple = None
    seconds: float = 0.0
    path: str = None
    skipped: str = None
    note: str = None          # e.g. "fan-triangulated": the scheme ran on a derived cage


@dataclass
class Context:
    outdir: str
    levels: int = 3
    cages: list = field(default_factory=lambda: list(CAGES))
    schemes: list = field(default_factory=available_schemes)
    readme: bool = False
    rows: list = field(default_factory=list)
    results: dict = field(default_factory=dict)     # (cage, scheme) -> refined Cage
    inputs: dict = field(default_factory=dict)      # cage name -> Cage
    failures: list = field(default_factory=list)    # (step, message): make the demo exit 1
    brep: list = field(default_factory=list)        # rows of the B-rep step
    figures: list = field(default_factory=list)     # records of the NURSS figures step


def log(text):
    print(text, flush=True)


# ---- step 1: subdivide --------------------------------------------------------------------
def triangulated(cage):
    """``cage`` fan-triangulated (:meth:`Cage.triangles`, no added points) with its tags: edge and
    corner sharpness (the fan keeps every edge), holes (on each hole's triangles), boundary mode
    and crease method."""
    holes = np.flatnonzero(np.repeat(np.asarray(cage.face_holes, dtype=bool),
                                     cage.face_sizes - 2))
    return Cage(cage.points, cage.triangles(), sharpness=cage.sharpness,
                corner_sharpness=cage.corner_sharpness, boundary=cage.boundary,
                crease_method=cage.crease_method, holes=holes.tolist())


def subdivide_all(ctx):
    """Every cage with every scheme to ``ctx.levels`` levels, limit points, written as OBJ (Loop on
    the fan triangulation of cages that have other polygons)."""
    for name in ctx.cages:
        cage = Cage.from_file(os.path.join(HERE, name + ".obj"))
        ctx.inputs[name] = cage
        tris = None
        for scheme in ctx.schemes:
            used, note = cage, None
            if scheme == "loop" and not (cage.face_sizes == 3).all():
                if tris is None:
                    tris = triangulated(cage)
                used, note = tris, "fan-triangulated"
            row = Row(name, scheme, (used.n_vertices, used.n_faces), note=note)
            ctx.rows.append(row)
            start = time.perf_counter()
            try:
                result = make_subdivider(scheme).refine(used, ctx.levels, limit=True)
            except CageError as exc:
                row.skipped = str(exc)
                log(f"  {name:12s} {scheme:16s} skipped: {exc}")
                continue
            row.seconds = time.perf_counter() - start
            row.path = os.path.join(ctx.outdir, f"{name}-{scheme}.obj")
            result.write(row.path)
            row.out_counts = (result.n_vertices, result.n_faces)
            ctx.results[(name, scheme)] = result
            log(f"  {name:12s} {scheme:16s} {cage.n_vertices:5d} -> {result.n_vertices:7d} "
                f"points in {row.seconds:.2f} s -> {os.path.relpath(row.path)}"
                f"{f' ({note})' if note else ''}")


# ---- step 2: pictures ---------------------------------------------------------------------
def view_frame(azimuth=-60.0, elevation=25.0):
    """(right, up, towards-viewer) unit vectors of a camera at these angles (degrees)."""
    a, e = np.radians(azimuth), np.radians(elevation)
    d = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])
    right = np.cross([0.0, 0.0, 1.0], d)
    right /= np.linalg.norm(right)
    return right, np.cross(d, right), d


def draw_mesh(ax, mesh, cage=None, frame=None, color=(0.56, 0.69, 0.86)):
    """A flat-shaded render of ``mesh`` (a Cage) on a 2-D matplotlib axes, with ``cage``'s
    edges on top: painter's order, back faces culled on closed meshes."""
    from matplotlib.collections import LineCollection, PolyCollection
    right, up, d = frame or view_frame()
    p = np.asarray(mesh.points)
    tri = mesh.triangles()
    corners = p[tri]
    n = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    facing = n @ d
    closed = not mesh.topology.boundary_edge_mask.any()
    keep = facing > 0 if closed else np.ones(len(tri), dtype=bool)
    corners, n, facing = corners[keep], n[keep], facing[keep]
    n = np.where(facing[:, None] < 0, -n, n)          # back faces of open sheets: lit as front
    light = right * 0.35 + up * 0.6 + d
    light /= np.linalg.norm(light)
    half = (light + d) / np.linalg.norm(light + d)
    fill = -right * 0.8 + up * 0.2 + d * 0.6            # a weaker light from the other side
    fill /= np.linalg.norm(fill)
    diffuse = np.clip(n @ light, 0.0, 1.0) + 0.3 * np.clip(n @ fill, 0.0, 1.0)
    spec = np.clip(n @ half, 0.0, 1.0) ** 40
    base = np.where((facing < 0)[:, None], np.array([0.86, 0.62, 0.50]), np.array(color))
    rgb = np.clip(base * (0.25 + 0.7 * diffuse)[:, None] + 0.3 * spec[:, None], 0.0, 1.0)
    depth = corners.mean(axis=1) @ d
    order = np.argsort(depth)
    screen = np.stack([corners @ right, corners @ up], axis=-1)[order]
    ax.add_collection(PolyCollection(screen, facecolors=rgb[order], edgecolors=rgb[order],
                                     linewidths=0.25, antialiaseds=False))
    if cage is not None:
        cp = np.asarray(cage.points)
        seg = np.stack([cp[cage.edges[:, 0]], cp[cage.edges[:, 1]]], axis=1)
        ax.add_collection(LineCollection(np.stack([seg @ right, seg @ up], axis=-1),
                                         colors=(0.1, 0.1, 0.15, 0.55), linewidths=0.6))
        cp_screen = np.c_[cp @ right, cp @ up]
        ax.plot(cp_screen[:, 0], cp_screen[:, 1], ".", color=(0.1, 0.1, 0.15), ms=1.5)


def _frame_axes(ax, points, frame, title):
    right, up, _ = frame
    s = np.c_[points @ right, points @ up]
    lo, hi = s.min(axis=0), s.max(axis=0)
    pad = 0.06 * (hi - lo).max()
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal")
    ax.set_axis_off()
    ax.set_title(title, fontsize=9)


def _figure(panels, columns, path, panel_size=3.2, suptitle=None):
    """``panels``: list of (mesh, cage, title); one shaded axes each, written to ``path``."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows = (len(panels) + columns - 1) // columns
    fig, axes = plt.subplots(rows, columns, figsize=(panel_size * columns, panel_size * rows),
                             squeeze=False)
    for ax in axes.ravel():
        ax.set_axis_off()
    for ax, (mesh, cage, title, frame) in zip(axes.ravel(), panels):
        frame = frame or view_frame()
        draw_mesh(ax, mesh, cage, frame)
        _frame_axes(ax, np.concatenate([mesh.points, cage.points]), frame, title)
    if suptitle:
        fig.suptitle(suptitle, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


#: camera angles per cage (azimuth, elevation)
VIEWS = {"grid_open": (-60.0, 35.0), "bracket": (-65.0, 40.0), "rook": (-60.0, 18.0),
         "torus": (-60.0, 40.0)}


def pictures(ctx):
    """One PNG per cage: a panel per scheme that accepted it, the cage drawn over the limit."""
    for name in ctx.cages:
        cage = ctx.inputs[name]
        frame = view_frame(*VIEWS.get(name, (-60.0, 25.0)))
        panels = [(ctx.results[(name, s)], cage, f"{s}\n{ctx.results[(name, s)].n_vertices:,} "
                   "points", frame) for s in ctx.schemes if (name, s) in ctx.results]
        if not panels:
            log(f"  {name}: no scheme accepted it, no picture")
            continue
        path = os.path.join(ctx.outdir, name + ".png")
        start = time.perf_counter()
        _figure(panels, len(panels), path, suptitle=f"{name} ({cage.n_vertices} cage points, "
                f"{ctx.levels} levels, limit surface)")
        log(f"  {os.path.relpath(path)} ({time.perf_counter() - start:.1f} s)")
    if ctx.readme:
        readme_picture(ctx)


def readme_picture(ctx, path=README_PICTURE):
    """The README's picture: a few cages (lines) over their limit surfaces."""
    choice = [("bracket", "catmull-clark"), ("rook", "catmull-clark"),
              ("crease_cube", "catmull-clark"), ("torus", "doo-sabin"),
              ("grid_open", "catmull-clark"), ("tri_blob", "loop")]
    panels = []
    for name, scheme in choice:
        if (name, scheme) not in ctx.results:
            scheme = next((s for s in ctx.schemes if (name, s) in ctx.results), None)
        if scheme is None:
            continue
        mesh = ctx.results[(name, scheme)]
        panels.append((mesh, ctx.inputs[name], f"{name}: {scheme}",
                       view_frame(*VIEWS.get(name, (-60.0, 25.0)))))
    os.makedirs(os.path.dirname(path), exist_ok=True)
    _figure(panels, 3, path, panel_size=3.0)
    log(f"  {os.path.relpath(path)}")


# ---- step 3: FreeCAD (hook) -------------------------------------------------------------------
def freecad_step(ctx):
    """HOOK for the FreeCAD layer: ``SubdivWorkbench.app.demo.run(outdir)`` if that module exists
    (it builds .FCStd documents and screenshots). Absent: skipped with a note."""
    import importlib
    try:
        app_demo = importlib.import_module("SubdivWorkbench.app.demo")
    except ModuleNotFoundError as exc:
        if exc.name in ("SubdivWorkbench.app", "SubdivWorkbench.app.demo"):
            log("  skipped: no FreeCAD demo step yet (SubdivWorkbench/app/demo.py)")
            return
        raise
    app_demo.run(ctx.outdir)


# ---- step 4: B-rep (STEP files) ---------------------------------------------------------------
def brep_step(ctx):
    """B-rep of each cage's Catmull-Clark limit (B-spline patches) written as STEP: needs FreeCAD
    (``SubdivWorkbench.app.brep_demo.run``); skipped with a note when it is not there."""
    try:
        app_demo = importlib.import_module("SubdivWorkbench.app.demo")
        app_demo._start_freecad()            # FreeCAD on sys.path, a user folder with the workbench
        import Part  # noqa: F401
        brep_demo = importlib.import_module("SubdivWorkbench.app.brep_demo")
    except ImportError as exc:
        log(f"  skipped: the B-rep step needs FreeCAD ({exc})")
        return
    target = os.path.join(ctx.outdir, "brep")
    ctx.brep = brep_demo.run(target, names=list(ctx.cages))
    if not ctx.brep:
        log("  no cage for the B-rep step (triangle-only cages are skipped)")
        return
    head = (f"{'cage':12s} {'cage F':>6s} {'B-rep F':>7s} {'type':6s} {'valid':5s} "
            f"{'normal dev':>10s} {'volume':>10s} {'STEP F':>6s} {'time':>7s}  file")
    log(head)
    log("-" * len(head))
    for r in ctx.brep:
        log(f"{r['name']:12s} {r['cage_faces']:6d} {r['brep_faces']:7d} {r['type']:6s} "
            f"{str(r['valid']):5s} {r['max_normal_deviation_deg']:9.3f}d "
            f"{format(r['volume'], '10.4g') if r['type'] == 'Solid' else '-':>10s} "
            f"{r['step_faces']:6d} {r['seconds']:6.2f}s  {os.path.relpath(r['step'])}")
    bad = [r["name"] for r in ctx.brep if r["step_faces"] != r["brep_faces"]]
    if bad:
        raise RuntimeError(f"STEP files read back with other face counts: {bad}")


# ---- step 5: NURSS figures --------------------------------------------------------------------
NURSS_FIGURES = os.path.join(HERE, "nurss_figures.py")


def nurss_figures_step(ctx):
    """The NURSS figures of ``examples/nurss_figures.py`` (``run(outdir)``) into ``out/nurss``;
    skipped with a note when that module, its ``run`` or the NURSS schemes are absent."""
    if not os.path.exists(NURSS_FIGURES):
        log(f"  skipped: {os.path.relpath(NURSS_FIGURES)} is absent")
        return
    missing = sorted({"nurss-cubic", "nurss-quadratic"} - set(available_schemes()))
    if missing:
        log(f"  skipped: schemes {missing} are not available")
        return
    spec = importlib.util.spec_from_file_location("nurss_figures", NURSS_FIGURES)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    run_figures = getattr(module, "run", None)
    if run_figures is None:
        log(f"  skipped: {os.path.relpath(NURSS_FIGURES)} has no run(outdir)")
        return
    ctx.figures = run_figures(os.path.join(ctx.outdir, "nurss")) or []
    for rec in ctx.figures:
        used = ", ".join(p["scheme"] + (f" ({p['knot_update']})" if p.get("knot_update") else "")
                         for p in rec.get("panels", []))
        log(f"  {rec.get('case', ''):18s} -> {os.path.relpath(rec['file'])}  [{used}]"
            f"{'' if rec.get('finite', True) else '  NOT FINITE'}")
    bad = [rec.get("case") for rec in ctx.figures if not rec.get("finite", True)]
    if bad:
        raise RuntimeError(f"NURSS figures with non-finite points: {bad}")


# ---- step 6: summary ----------------------------------------------------------------------
def summary(ctx):
    """The table of what was made."""
    head = f"{'cage':12s} {'scheme':16s} {'cage V/F':>10s} {'limit V/F':>15s} {'time':>7s}  result"
    log(head)
    log("-" * len(head))
    for r in ctx.rows:
        cage = f"{r.cage_counts[0]}/{r.cage_counts[1]}"
        if r.skipped:
            log(f"{r.cage:12s} {r.scheme:16s} {cage:>10s} {'-':>15s} {'-':>7s}  skipped: "
                f"{r.skipped[:60]}")
        else:
            out = f"{r.out_counts[0]}/{r.out_counts[1]}"
            log(f"{r.cage:12s} {r.scheme:16s} {cage:>10s} {out:>15s} {r.seconds:6.2f}s  "
                f"{os.path.relpath(r.path)}{f' ({r.note})' if r.note else ''}")
    done = sum(1 for r in ctx.rows if not r.skipped)
    log(f"{done} surfaces, {len(ctx.rows) - done} skipped, in {os.path.relpath(ctx.outdir)}/")
    if ctx.brep:
        log(f"{len(ctx.brep)} B-reps as STEP ({sum(bool(r['valid']) for r in ctx.brep)} valid) "
            f"in {os.path.relpath(os.path.join(ctx.outdir, 'brep'))}/")
    if ctx.figures:
        log(f"{len(ctx.figures)} NURSS figures in "
            f"{os.path.relpath(os.path.join(ctx.outdir, 'nurss'))}/")


STEPS = [subdivide_all, pictures, freecad_step, brep_step, nurss_figures_step, summary]


def add_step(function, before=None):
    """Add ``function(ctx)`` to :data:`STEPS` (before the step ``before`` if given)."""
    STEPS.insert(STEPS.index(before) if before in STEPS else len(STEPS), function)


def run(ctx, steps=None):
    """Run the steps in order; a step that raises is reported and the rest still run."""
    for step in steps or STEPS:
        doc = (step.__doc__ or "").strip().splitlines()
        log(f"== {step.__name__}: {doc[0] if doc else ''}")
        start = time.perf_counter()
        try:
            step(ctx)
        except Exception as exc:            # report, keep going, fail at the end
            import traceback
            traceback.print_exc()
            ctx.failures.append((step.__name__, f"{type(exc).__name__}: {exc}"))
        log(f"   ({time.perf_counter() - start:.1f} s)")
    for name, message in ctx.failures:
        print(f"demo step {name} failed: {message}", file=sys.stderr)
    return 1 if ctx.failures else 0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--levels", type=int, default=3)
    parser.add_argument("--outdir", default=os.path.join(ROOT, "out"))
    parser.add_argument("--cages", help="comma-separated subset of " + ",".join(CAGES))
    parser.add_argument("--schemes", help="comma-separated subset of the available schemes")
    parser.add_argument("--readme", action="store_true",
                        help="also write " + os.path.relpath(README_PICTURE, ROOT))
    parser.add_argument("--skip", action="append", default=[], metavar="STEP",
                        choices=[s.__name__ for s in STEPS],
                        help="leave out a step (e.g. freecad_step); repeatable")
    args = parser.parse_args(argv)
    ctx = Context(outdir=os.path.abspath(args.outdir), levels=args.levels, readme=args.readme)
    if args.cages:
        ctx.cages = [c for c in args.cages.split(",") if c]
        unknown = sorted(set(ctx.cages) - set(CAGES))
        if unknown:
            parser.error(f"unknown cages {unknown}; choose from {CAGES}")
    if args.schemes:
        ctx.schemes = [s for s in args.schemes.split(",") if s]
        unknown = sorted(set(ctx.schemes) - set(available_schemes()))
        if unknown:
            parser.error(f"unknown schemes {unknown}; available: {available_schemes()}")
    os.makedirs(ctx.outdir, exist_ok=True)
    log(f"SubdivWorkbench demo: {len(ctx.cages)} cages x {len(ctx.schemes)} schemes "
        f"({', '.join(ctx.schemes)}), {ctx.levels} levels, limit surface -> "
        f"{os.path.relpath(ctx.outdir)}/")
    return run(ctx, [s for s in STEPS if s.__name__ not in args.skip])


if __name__ == "__main__":
    sys.exit(main())
