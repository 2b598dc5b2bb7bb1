"""B-rep within a tolerance (App layer): the entry point :func:`build_shape_within` that
``SubdivShape`` calls with its ``Tolerance`` / ``AngularTolerance``.

- Loop: B-spline faces fitted to the limit (:mod:`..core.loop_patches`), refined per triangle
  (spans, then graded corner regions at extraordinary vertices) until the distance to the core's
  exact limit points and the normal angles (to the limit normals and between faces across smooth
  edges) are within the tolerances, or the finest fit is reached; the achieved maxima are
  reported either way.
- Cubic NURSS cages the exact patches refuse: the same kind of fitted faces on the quads of the
  first level (:mod:`..core.quad_fit`), graded the same way.
- The other schemes: the exact patches of :mod:`.brep` with the smallest corner-cell ``depth`` (up
  to ``max_depth``) whose normal deviation along the spokes of the extraordinary corners is within
  the angular tolerance and whose corner-cell gap is within the positional one.
"""

import time

import numpy as np

from ..core import CageError
from ..core import loop_patches as lp
from ..core import bspline_patches as bp
from . import brep

#: default positional tolerance relative to the cage size
DEFAULT_RELATIVE = 1e-4
DEFAULT_ANGLE = 0.5


def tolerance_of(cage, tolerance):
    size = max(cage.bounding_size(), 1e-300)
    return DEFAULT_RELATIVE * size if not tolerance or tolerance <= 0 else float(tolerance)


#: limit-point budget of the Loop fit: the check refinement (``max_level + 4`` levels) stays
#: under this many faces, which sets how far triangles may be refined (1 to 3 levels)
LOOP_BUDGET = 2e6


def loop_max_level(cage, budget=LOOP_BUDGET):
    level = 1
    while level < 3 and cage.n_faces * 4.0 ** (level + 5) <= budget:
        level += 1
    return level


def build_loop_shape(cage, tolerance=None, angular_tolerance=DEFAULT_ANGLE, solid=True,
                     max_level=None):
    """``(shape, info)`` of fitted faces on a Loop cage (see the module docstring); triangles are
    refined up to ``max_level`` (default :func:`loop_max_level`)."""
    t0 = time.perf_counter()
    if max_level is None:
        max_level = loop_max_level(cage)
    tol = tolerance_of(cage, tolerance)
    fs = lp.fit_loop(cage, tol, angular_tolerance, max_level=max_level)
    t1 = time.perf_counter()
    shape, info = brep.shape_from_patches(fs, None, solid)
    r = fs.report
    size = max(cage.bounding_size(), 1e-300)
    info.update(cage_faces=cage.n_faces, patches_s=t1 - t0, total_s=time.perf_counter() - t0,
                summary=f"loop: {cage.n_faces} triangles -> {len(fs.patches)} fitted faces",
                irregular_vertices=int((cage.valence != 6).sum()),
                max_gap=0.0, max_angle=max(r.max_angle, r.max_g1), cone_points=0,
                fitted=len(fs.patches), exact=0, max_dev=r.max_dev, max_dev_rel=r.max_dev / size,
                fit_angle=r.max_angle, fit_g1=r.max_g1, tolerance_abs=tol,
                angular_tolerance=float(angular_tolerance), within=bool(r.within),
                level_counts=r.extra.get("level_counts"), check_level=r.check_level,
                grade_counts=r.extra.get("grade_counts"))
    if not info["valid"]:
        raise CageError(f"B-rep: the sewn shape is not valid ({info})")
    return shape, info


def build_fitted_quads(cage, scheme, tolerance, angular_tolerance=DEFAULT_ANGLE, solid=True):
    """``(shape, info)`` of faces fitted to a primal quad scheme's limit (:mod:`..core.quad_fit`),
    for cages the exact patches refuse (unequal NURSS intervals at extraordinary vertices,
    non-tensor interval layouts)."""
    from ..core import quad_fit
    t0 = time.perf_counter()
    fs = quad_fit.fit_quads(cage, scheme, tolerance, angular_tolerance)
    t1 = time.perf_counter()
    shape, info = brep.shape_from_patches(fs, None, solid)
    r = fs.report
    size = max(cage.bounding_size(), 1e-300)
    info.update(cage_faces=cage.n_faces, patches_s=t1 - t0, total_s=time.perf_counter() - t0,
                irregular_vertices=0, max_gap=0.0, max_angle=max(r.max_angle, r.max_g1),
                cone_points=0, fitted=len(fs.patches), exact=0, max_dev=r.max_dev,
                max_dev_rel=r.max_dev / size, fit_angle=r.max_angle, fit_g1=r.max_g1,
                tolerance_abs=tolerance, angular_tolerance=float(angular_tolerance),
                within=bool(r.within), level_counts=r.extra.get("level_counts"),
                check_level=r.check_level, grade_counts=r.extra.get("grade_counts"))
    info["regions"] = {"fitted": {"faces": len(fs.patches), "max_dev": r.max_dev,
                                  "max_angle": r.max_angle, "max_g1": r.max_g1,
                                  "graded_levels": len(r.extra.get("grade_counts", [0])) - 1}}
    if not info["valid"]:
        raise CageError(f"B-rep: the sewn shape is not valid ({info})")
    return shape, info


def build_shape_within(cage, scheme, tolerance=None, angular_tolerance=DEFAULT_ANGLE,
                       max_depth=6, solid=True, progress=None):
    """``(shape, info)``: the B-rep of ``cage`` within the tolerances (module docstring);
    ``info["within"]`` says whether they were met, ``info["regions"]`` the achieved maxima.
    ``progress(done, total)`` is called while the faces are sewn (it may raise ``Cancelled``)."""
    if scheme == "loop":
        shape, info = build_loop_shape(cage, tolerance, angular_tolerance, solid)
        info["regions"] = {"fitted": {"faces": info["fitted"], "max_dev": info["max_dev"],
                                      "max_angle": info["fit_angle"], "max_g1": info["fit_g1"],
                                      "graded_levels": len(info.get("grade_counts") or [0]) - 1}}
        return shape, info
    tol = tolerance_of(cage, tolerance)
    size = max(cage.bounding_size(), 1e-300)
    if scheme == "nurss-cubic":
        try:
            bp.extract_patches(cage, scheme=scheme, depth=1)
        except CageError as exc:          # no exact patches: fitted faces (core/quad_fit.py)
            shape, info = build_fitted_quads(cage, scheme, tol, angular_tolerance, solid)
            info["exact_refused"] = str(exc)
            return shape, info
    top = max(1, int(max_depth))
    if scheme not in ("catmull-clark", "nurss-cubic"):
        top = min(top, 3)                   # biquadratic corner cells: at most depth 3
    # measured on the patches (numpy), the B-rep made once at the depth chosen. The spoke angle
    # about halves and the corner-cell deviation falls about 4x per level: after depth 1 the
    # search jumps to the predicted depth, then goes on one level at a time
    t0 = time.perf_counter()
    depth, ps, dev, check = 1, None, 0.0, 0
    while True:
        # corner cells of 2^-depth (no local grading below it: corner_deviation below samples
        # the cells at dyadic parameters two levels down)
        ps = bp.extract_patches(cage, scheme=scheme, depth=depth, corner_levels=0)
        if not len(ps.irregular_vertices):
            dev, check = 0.0, 0
            break
        sc = [(g, a) for g, a, kind in bp.spoke_continuity(ps).values() if kind != "cone"]
        gap = max([g for g, _ in sc], default=0.0)
        ang = max([a for _, a in sc], default=0.0)
        dev, check = corner_deviation(ps, scheme)
        ok = ang <= angular_tolerance and gap <= tol and not dev > tol
        if ok or depth >= top:
            break
        want = depth + 1
        if ang > angular_tolerance:
            want = max(want, depth + int(np.ceil(np.log2(ang / angular_tolerance))))
        if dev > tol:
            want = max(want, depth + int(np.ceil(np.log(dev / tol) / np.log(4.0))))
        depth = min(want, top)
    t1 = time.perf_counter()
    shape, info = brep.shape_from_patches(ps, None, solid, progress=progress)
    sc = bp.spoke_continuity(ps)
    smooth = [(g, a) for g, a, kind in sc.values() if kind != "cone"]
    info.update(cage_faces=cage.n_faces, patches_s=t1 - t0, total_s=time.perf_counter() - t0,
                summary=ps.summary(), irregular_vertices=len(ps.irregular_vertices),
                max_gap=max([g for g, _ in smooth], default=0.0) / size,
                max_angle=max([a for _, a in smooth], default=0.0),
                cone_points=sum(1 for *_, kind in sc.values() if kind == "cone"))
    if not info["valid"]:
        raise CageError(f"B-rep: the sewn shape is not valid ({info})")
    info["depth"] = depth
    info["corner_dev"], info["corner_check_level"] = dev, check
    info.update(tolerance_abs=tol, angular_tolerance=float(angular_tolerance),
                within=bool(info["max_angle"] <= angular_tolerance
                            and max(info["max_gap"] * size, dev) <= tol),
                max_dev=max(info["max_gap"] * size, dev))
    info["regions"] = {"exact": {"faces": info["faces"]},
                       "corner cells": {"corners": info["irregular_vertices"],
                                        "depth": info["depth"],
                                        "spoke_gap": info["max_gap"] * size,
                                        "max_dev": info["corner_dev"],
                                        "max_angle": info["max_angle"]}}
    return shape, info


def status_text(info, seconds):
    """One line for ``SubdivShape.Status``: counts, the achieved maxima per region, validity."""
    head = f"{info['type']}, {info['faces']} B-spline faces from {info['cage_faces']} cage faces"
    parts = []
    for name, reg in info.get("regions", {}).items():
        bits = [f"{k.replace('_', ' ')} {v:.2e}" if isinstance(v, float) else
                f"{k.replace('_', ' ')} {v}" for k, v in reg.items()]
        parts.append(f"{name}: " + ", ".join(bits))
    within = "within" if info.get("within") else "NOT within"
    return (f"{head}; {'; '.join(parts)}; {within} {info['tolerance_abs']:.2e} and "
            f"{info['angular_tolerance']:g} deg; valid; {seconds:.2f} s")


def corner_deviation(ps, scheme, budget=3e6, extra=2):
    """Largest distance (absolute) of the corner cells of ``ps`` to the limit surface: each cell
    sampled at the dyadic parameters ``k / 2^s`` (``s`` = depth + ``extra`` levels below the base,
    fewer where the refinement would pass ``budget`` faces), where an exact patch has the core's
    limit points ``s`` levels down; the distance is to the nearest of those. ``(deviation,
    level)``; 0 without corner cells; ``(nan, level)`` where ``s`` would not pass the depth (the
    cell corners alone are exact: nothing to measure)."""
    from scipy.spatial import cKDTree

    from ..core import subdivide
    cells = [(p, c) for p in ps.patches for c in p.corner_cells]
    if not cells:
        return 0.0, 0
    s = int(ps.depth) + extra
    while s > int(ps.depth) and ps.base.n_faces * 4.0 ** s > budget:
        s -= 1
    if s <= int(ps.depth):
        return float("nan"), ps.base_level + s
    step = 2.0 ** -s
    pts = []
    for p, ((u0, u1), (v0, v1)) in cells:
        us = np.arange(np.ceil(u0 / step - 1e-9), np.floor(u1 / step + 1e-9) + 1) * step
        vs = np.arange(np.ceil(v0 / step - 1e-9), np.floor(v1 / step + 1e-9) + 1) * step
        if len(us) and len(vs):
            pts.append(p.evaluate_grid(us, vs).reshape(-1, 3))
    ref = subdivide(ps.base, scheme, s, limit=True).points
    d = cKDTree(ref).query(np.concatenate(pts))[0]
    return float(d.max()), ps.base_level + s
