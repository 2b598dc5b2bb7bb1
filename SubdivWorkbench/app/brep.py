"""B-rep of a subdivision limit surface: B-spline faces (``Part.BSplineSurface``), sewn into a
shell, a ``Part.Solid`` for closed cages (App layer, no GUI).

The patches come from :mod:`SubdivWorkbench.core.bspline_patches` (exact where the surface is a
spline, a small approximated corner cell at each irregular vertex). Surfaces are made with
``buildFromPolesMultsKnots`` (the constructor ignores the periodic flags, which must be bool);
the faces are sewn by OCCT (``sewShape``: shared edges become one edge, T-junctions of packed
rectangles are cut), and the shell of a closed cage becomes a solid with outward orientation.
"""

import time

import numpy as np

import FreeCAD
import Part

from ..core import CageError
from ..core import bspline_patches as bp

#: sewing tolerance relative to the cage size (patch boundaries agree to ~1e-14 of it)
SEW_TOLERANCE = 1e-7


def surface_of(patch):
    """One ``Part.BSplineSurface`` from a core :class:`~..core.bspline_patches.Patch`."""
    (uk, um), (vk, vm) = patch.mults()
    poles = [[FreeCAD.Vector(*p) for p in row] for row in patch.poles.tolist()]
    s = Part.BSplineSurface()
    s.buildFromPolesMultsKnots(poles, [int(m) for m in um], [int(m) for m in vm],
                               [float(k) for k in uk], [float(k) for k in vk], False, False,
                               int(patch.degree[0]), int(patch.degree[1]))
    return s


def faces_of(patchset, progress=None):
    """One face per patch; ``progress(done, total)`` (may raise ``Cancelled``) every 64 faces."""
    if progress is None:
        return [Part.Face(surface_of(p)) for p in patchset.patches]
    faces = []
    for k, p in enumerate(patchset.patches):       # OCCT builds one face per call anyway
        if k % 64 == 0:
            progress(k, len(patchset.patches))
        faces.append(Part.Face(surface_of(p)))
    return faces


def shape_from_patches(patchset, tolerance=None, solid=True, progress=None):
    """``(shape, info)``: the sewn shell (or solid when closed and ``solid``) of the patches.
    ``progress(done, total)`` counts the faces, then once before the sewing (OCCT's sewing
    cannot be stopped); it may raise ``Cancelled``."""
    size = max(patchset.base.bounding_size(), 1e-300)
    tol = SEW_TOLERANCE * size if tolerance is None else float(tolerance)
    t0 = time.perf_counter()
    faces = faces_of(patchset, progress)
    if progress is not None:
        progress(len(faces), len(faces))
    t1 = time.perf_counter()
    if len(faces) == 1:
        sewn = Part.Shell(faces)
    else:
        sewn = Part.makeCompound(faces)
        sewn.sewShape(tol)
    shells = sewn.Shells if sewn.ShapeType != "Shell" else [sewn]
    if not shells:
        raise CageError("B-rep: sewing gave no shell")
    closed = all(s.isClosed() for s in shells)
    if closed and solid:
        solids = []
        for s in shells:
            so = Part.Solid(s)
            if so.Volume < 0:
                so.reverse()
            solids.append(so)
        shape = solids[0] if len(solids) == 1 else Part.makeCompound(solids)
    else:
        shape = shells[0] if len(shells) == 1 else Part.makeCompound(shells)
    t2 = time.perf_counter()
    info = dict(patches=len(faces), faces=len(shape.Faces), edges=len(shape.Edges),
                shells=len(shells), closed=bool(closed), type=shape.ShapeType,
                valid=bool(shape.isValid()), surfaces_s=t1 - t0, sew_s=t2 - t1,
                tolerance=tol)
    return shape, info


def build_shape(cage, scheme="catmull-clark", depth=3, tolerance=None, solid=True, report=False,
                progress=None):
    """``(shape, info)``: the limit surface of ``cage`` as a valid B-rep (see the module docstring).

    ``info`` has counts, times, the patch summary and the spoke continuity measured on the patches
    (``max_gap``, ``max_angle`` in degrees over smooth irregular vertices, ``cone_points``; numpy,
    along every spoke of every extraordinary point, where the only G1 defect is). ``report=True``
    adds :func:`continuity_report` of the B-rep (every shared edge, evaluated by OCCT; seconds on
    big shapes) as ``info["report"]`` and takes the larger of both. ``progress(done, total)``
    is called along the way and may raise ``Cancelled`` (see :mod:`.progress`)."""
    t0 = time.perf_counter()
    # stages on one bar of 100: patches 0-45, faces 45-50, sewing 50-100 (measured on the
    # rook cage: patches 8.7 s, faces 0.2 s, sewing 6.9 s)
    stage = None
    if progress is not None:
        def stage(lo, hi):
            return lambda done, total: progress(lo + (hi - lo) * done // max(total, 1), 100)
        progress(0, 100)
    ps = bp.extract_patches(cage, scheme=scheme, depth=depth,
                            progress=stage(0, 45) if stage else None)
    t1 = time.perf_counter()
    shape, info = shape_from_patches(ps, tolerance, solid, stage(45, 50) if stage else None)
    sc = bp.spoke_continuity(ps)
    size = max(cage.bounding_size(), 1e-300)
    smooth = [(g, a) for g, a, kind in sc.values() if kind != "cone"]
    if report:
        rep = continuity_report(shape)
        info["report"] = {k: v for k, v in rep.items() if k != "edges"}
        smooth.append((rep["max_gap"], rep["max_angle"]))
    info.update(cage_faces=cage.n_faces, patches_s=t1 - t0, total_s=time.perf_counter() - t0,
                summary=ps.summary(), irregular_vertices=len(ps.irregular_vertices),
                max_gap=max([g for g, _ in smooth], default=0.0) / size,
                max_angle=max([a for _, a in smooth], default=0.0),
                cone_points=sum(1 for *_, kind in sc.values() if kind == "cone"))
    if not info["valid"]:
        raise CageError(f"B-rep: the sewn shape is not valid ({info})")
    return shape, info


def continuity_report(shape, samples=7):
    """Position gap and normal deviation on every edge shared by two faces of ``shape``.

    Returns ``{"edges": [(edge index, gap, angle in degrees), ...], "max_gap", "max_angle",
    "shared_edges", "free_edges"}``: samples along each edge are projected onto both faces; the gap
    is the largest distance between the two surface points, the angle between the face normals
    (``normalAt`` follows the face orientation)."""
    faces = shape.Faces
    owners = {}
    for fi, f in enumerate(faces):
        for e in f.Edges:
            owners.setdefault(e.hashCode(), []).append((fi, e))
    rows, free = [], 0
    edges = shape.Edges
    index = {e.hashCode(): i for i, e in enumerate(edges)}
    for key, users in owners.items():
        distinct = {fi for fi, _ in users}
        if len(distinct) < 2:
            if len(users) == 1:
                free += 1
            continue
        (f1, e), (f2, _) = users[0], users[1]
        if e.isDegenerated() if hasattr(e, "isDegenerated") else False:
            continue
        a, b = e.FirstParameter, e.LastParameter
        gap, ang = 0.0, 0.0
        # dense near the ends, where extraordinary corners put their small approximated cells
        ends = np.array([1 / 128, 1 / 64, 1 / 32, 1 / 16, 1 / 8])
        mid = np.linspace(0, 1, samples + 2)[1:-1]
        for t in a + (b - a) * np.unique(np.concatenate([ends, mid, 1 - ends])):
            p = e.valueAt(float(t))
            pts, nrm = [], []
            for fi in (f1, f2):
                face = faces[fi]
                u, v = face.Surface.parameter(p)
                pts.append(face.Surface.value(u, v))
                nrm.append(face.normalAt(u, v))
            gap = max(gap, (pts[0] - pts[1]).Length)
            c = max(-1.0, min(1.0, nrm[0].dot(nrm[1]) / max(nrm[0].Length * nrm[1].Length,
                                                            1e-300)))
            ang = max(ang, float(np.degrees(np.arccos(c))))
        rows.append((index.get(key, -1), gap, ang))
    return {"edges": rows, "max_gap": max([r[1] for r in rows], default=0.0),
            "max_angle": max([r[2] for r in rows], default=0.0),
            "shared_edges": len(rows), "free_edges": free}


def mesh_volume(points, triangles):
    """Volume enclosed by a closed triangle mesh (divergence theorem)."""
    p = np.asarray(points, dtype=float)
    t = np.asarray(triangles)
    a, b, c = p[t[:, 0]], p[t[:, 1]], p[t[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


EXPORT_FORMATS = {"step": "step", "stp": "step", "iges": "iges", "igs": "iges", "brep": "brep",
                  "brp": "brep"}


def export(shape, path):
    """Write ``shape`` to ``path`` as STEP, IGES or BREP (chosen by the extension)."""
    ext = str(path).rsplit(".", 1)[-1].lower()
    kind = EXPORT_FORMATS.get(ext)
    if kind is None:
        raise ValueError(f"export to .{ext} is not supported; use .step/.stp, .iges/.igs or "
                         f".brep/.brp")
    if kind == "step":
        shape.exportStep(str(path))
    elif kind == "iges":
        shape.exportIges(str(path))
    else:
        shape.exportBrep(str(path))
    return str(path)


def precise_volume(shape, order=5):
    """Volume of a closed B-spline shape by Gauss quadrature on every knot span of every face,
    evaluated by OCCT (``getD0``/``getDN``): ``1/3 sum X . (X_u x X_v)``. ``shape.Volume`` uses one
    Gauss rule per face, which loses ~1e-4 on faces with many knot spans."""
    g, w = np.polynomial.legendre.leggauss(order)
    total = 0.0
    for face in shape.Faces:
        s = face.Surface
        sign = -1.0 if face.Orientation == "Reversed" else 1.0
        ku, kv = s.getUKnots(), s.getVKnots()
        acc = 0.0
        for a0, a1 in zip(ku[:-1], ku[1:]):
            us = (a0 + a1) / 2 + (a1 - a0) / 2 * g
            for b0, b1 in zip(kv[:-1], kv[1:]):
                vs = (b0 + b1) / 2 + (b1 - b0) / 2 * g
                jac = (a1 - a0) * (b1 - b0) / 4
                for u, wu in zip(us, w):
                    for v, wv in zip(vs, w):
                        x = s.getD0(u, v)
                        n = s.getDN(u, v, 1, 0).cross(s.getDN(u, v, 0, 1))
                        acc += wu * wv * jac * x.dot(n)
        total += sign * acc / 3.0
    return total
