"""The demo's FreeCAD step: a document per example cage and scheme (with creased and non-uniform
variants), saved as .FCStd and STL, and screenshots taken in a real FreeCAD window under Xvfb.

    /usr/bin/python3 -c "from SubdivWorkbench.app.demo import run; run('out')"

(``examples/demo.py`` calls :func:`run`.) Writes ``<outdir>/freecad/<cage>-<variant>.FCStd``,
``.stl``, ``.png`` and ``index.json`` (what was made, counts, times, errors).
"""

import glob
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FREECAD_LIB = os.environ.get("FREECAD_LIB", "/usr/lib/freecad-python3/lib")
MAX_POINTS = 150_000


def _log(text):
    print(text, flush=True)


def _user_home():
    """A FreeCAD user folder whose Mod/ holds this checkout (so documents restore our proxies)."""
    home = tempfile.mkdtemp(prefix="subdiv-demo-home-")
    os.makedirs(os.path.join(home, "Mod"))
    os.symlink(ROOT, os.path.join(home, "Mod", "SubdivWorkbench"))
    return home


def _start_freecad():
    if "FreeCAD" not in sys.modules:
        os.environ.setdefault("FREECAD_USER_HOME", _user_home())
    from ..headless import start_freecad
    return start_freecad(FREECAD_LIB)


def variants(cage, schemes):
    """``[(variant name, scheme, {"sharpness": .., "knots": ..})]`` for one example cage."""
    from ..core import CageError, make_subdivider
    out = []
    tris = bool((cage.face_sizes == 3).all())
    for scheme in schemes:
        if scheme == "loop" and not tris:
            continue
        try:
            make_subdivider(scheme).check(cage)
        except CageError:
            continue
        out.append((scheme, scheme, {}))
    first = cage.faces[0]
    ring = [(first[k], first[(k + 1) % len(first)]) for k in range(len(first))]
    out.append(("catmull-clark-creased", "catmull-clark",
                {"sharpness": {e: float("inf") for e in ring}}))
    nurss = [s for s in ("nurss-cubic", "nurss-quadratic") if s in schemes]
    if nurss:
        knots = {}
        for i, j in ring:
            knots[(i, j)] = knots[(j, i)] = 0.25
        out.append((f"{nurss[0]}-nonuniform", nurss[0], {"knots": knots}))
    return out


def build_documents(outdir, levels=3, cages=None):
    """Documents for every example cage x variant; returns the index rows."""
    FreeCAD = _start_freecad()
    from ..core import available_schemes, io, make_subdivider
    from . import api, edgedata
    paths = cages or sorted(glob.glob(os.path.join(ROOT, "examples", "*.obj")))
    rows = []
    for path in paths:
        name = os.path.splitext(os.path.basename(path))[0]
        cage = io.read(path)
        for variant, scheme, extra in variants(cage, available_schemes()):
            label = f"{name}-{variant}"
            row = {"cage": name, "variant": variant, "scheme": scheme}
            sub = make_subdivider(scheme)
            lv = levels
            while lv > 1 and sub.estimate(cage, lv) > MAX_POINTS:
                lv -= 1
            start = time.perf_counter()
            doc = FreeCAD.newDocument(label.replace("-", "_"))
            try:
                obj = api.make_subdiv_surface(points=cage.points, faces=cage.faces, scheme=scheme,
                                              levels=lv, doc=doc, boundary=cage.boundary,
                                              recompute=False)
                obj.Label = label
                sharp = {**cage.sharpness, **extra.get("sharpness", {})}
                knots = {**cage.knots, **extra.get("knots", {})}
                obj.Sharpness = {edgedata.key(min(i, j), max(i, j)): edgedata.format_value(s)
                                 for (i, j), s in sharp.items()}
                obj.KnotSpacings = {edgedata.key(i, j): edgedata.format_value(d)
                                    for (i, j), d in knots.items()}
                # OBJ tags: t corner, t hole, t creasemethod
                obj.CornerSharpness = {str(i): edgedata.format_value(s)
                                       for i, s in cage.corner_sharpness.items()}
                obj.HoleFaces = [int(f) for f in np.flatnonzero(cage.face_holes)]
                obj.CreaseMethod = cage.crease_method
                doc.recompute()
                row.update(levels=lv, valid=bool(obj.isValid()), status=obj.Status,
                           points=obj.Mesh.CountPoints, triangles=obj.Mesh.CountFacets)
                base = os.path.join(outdir, label)
                doc.saveAs(base + ".FCStd")
                if obj.isValid():
                    api.export_mesh(obj, base + ".stl")
                row["fcstd"] = base + ".FCStd"
            except Exception as exc:          # one bad example must not stop the demo
                row.update(valid=False, status=f"{type(exc).__name__}: {exc}")
            finally:
                FreeCAD.closeDocument(doc.Name)
            row["seconds"] = round(time.perf_counter() - start, 3)
            rows.append(row)
            _log(f"  {label:42s} {'ok ' if row['valid'] else 'ERR'} {row['status'][:90]}")
    return rows


def screenshots(rows, timeout=600):
    """PNG next to each saved document, taken in ``freecad`` under ``xvfb-run``."""
    jobs = [{"fcstd": r["fcstd"], "png": r["fcstd"][:-6] + ".png"} for r in rows if r.get("fcstd")]
    if not jobs:
        return "no documents"
    if shutil.which("xvfb-run") is None or shutil.which("freecad") is None:
        return "skipped: xvfb-run or freecad not found"
    tmp = tempfile.mkdtemp(prefix="subdiv-shots-")
    job_file, result = os.path.join(tmp, "jobs.json"), os.path.join(tmp, "result.json")
    with open(job_file, "w") as f:
        json.dump(jobs, f)
    env = dict(os.environ, FREECAD_USER_HOME=_user_home(), SUBDIV_SHOTS_JOBS=job_file,
               SUBDIV_SHOTS_RESULT=result, QTWEBENGINE_CHROMIUM_FLAGS="--no-sandbox")
    env.pop("PYTHONPATH", None)
    script = os.path.join(ROOT, "SubdivWorkbench", "gui", "screenshots.py")
    subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24", "freecad", script],
                   env=env, capture_output=True, timeout=timeout, cwd="/")
    if not os.path.exists(result):
        return "failed: FreeCAD wrote no result"
    with open(result) as f:
        done = json.load(f)
    for r in rows:
        png = r.get("fcstd", "")[:-6] + ".png"
        if done.get(png) is True:
            r["png"] = png
    return f"{sum(v is True for v in done.values())} of {len(jobs)} screenshots"


def run(outdir, levels=3, cages=None, pictures=True):
    """The whole FreeCAD step into ``<outdir>/freecad``; returns the index rows."""
    target = os.path.join(os.path.abspath(outdir), "freecad")
    os.makedirs(target, exist_ok=True)
    _log(f"FreeCAD documents -> {target}")
    rows = build_documents(target, levels, cages)
    note = screenshots(rows) if pictures else "skipped"
    _log(f"  screenshots: {note}")
    from ..core.files import write_atomic
    write_atomic(os.path.join(target, "index.json"),
                 json.dumps({"screenshots": note, "documents": rows}, indent=1))
    return rows
