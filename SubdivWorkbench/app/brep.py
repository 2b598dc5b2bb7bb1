"""B-rep of a subdivision limit surface: B-spline faces (``Part.BSplineSurface``), sewn into a
shell per connected piece, a ``Part.Solid`` for each closed piece, a compound of them when the cage
has several pieces (App layer, no GUI).

The patches come from :mod:`SubdivWorkbench.core.bspline_patches` (exact where the surface is a
spline, a small approximated corner cell at each irregular vertex). Surfaces are made with
``buildFromPolesMultsKnots`` (the constructor ignores the periodic flags, which must be bool);
the faces are sewn by OCCT (``sewShape``: shared edges become one edge, T-junctions of packed
rectangles are cut), every closed shell becomes a solid with outward orientation (a point beyond
its bounding box must classify outside), and the face count and area are checked against the
patches, so no patch is dropped silently.
"""

import time

import numpy as np

import FreeCAD
import Part

from ..core import CageError
from ..core import bspline_patches as bp

#: sewing tolerance relative to the cage size (patch boundaries agree to ~1e-14 of it)
SEW_TOLERANCE = 1e-7
#: relative difference allowed between the areas of the patch faces and of the sewn shape
AREA_TOLERANCE = 1e-3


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


def _outward(solid):
    """``solid`` oriented outward: a point beyond its bounding box must classify as outside
    (``isInside`` is ~10x cheaper than the sign of ``Volume`` on many-span faces)."""
    bb = solid.BoundBox
    far = FreeCAD.Vector(bb.XMax + max(bb.DiagonalLength, 1e-300), bb.YMax, bb.ZMax)
    if solid.isInside(far, 0.0, True):
        solid.reverse()
    return solid


def _pieces(sewn, faces):
    """Shells of the sewn shape, and a one-face shell for every face sewing left in no shell (a
    piece of one patch, or a face that touches nothing)."""
    shells = [sewn] if sewn.ShapeType == "Shell" else list(sewn.Shells)
    if sewn.ShapeType == "Face":
        return [Part.Shell([sewn])]
    in_shell = {f.hashCode() for s in shells for f in s.Faces}
    loose = [f for f in sewn.Faces if f.hashCode() not in in_shell]
    return shells + [Part.Shell([f]) for f in loose]


def shape_from_patches(patchset, tolerance=None, solid=True, check_area=False, progress=None):
    """``(shape, info)``: the sewn B-rep of the patches: one shell per connected piece (a solid
    when it is closed and ``solid``), a compound when there are several pieces. Every patch must
    end up in the result: the face count (and with ``check_area`` the total area, by OCCT) is
    checked against the patches' faces (a ``CageError`` names the difference).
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
    shells = _pieces(sewn, faces)
    if not shells:
        raise CageError("B-rep: sewing gave no shell")
    parts = []
    for s in shells:
        if solid and s.isClosed():
            parts.append(_outward(Part.Solid(s)))
        else:
            parts.append(s)
    shape = parts[0] if len(parts) == 1 else Part.makeCompound(parts)
    closed = all(s.isClosed() for s in shells)
    # every patch is a face of the result: sewing merges edges and never faces, so the count is
    # the check (OCCT's Area costs ~10 ms a many-span face: measured in the tests, and with
    # check_area, against the patches' faces)
    if len(shape.Faces) != len(faces):
        raise CageError(f"B-rep: the sewn shape has {len(shape.Faces)} faces, the patches "
                        f"{len(faces)}: sewing lost faces")
    if check_area:
        areas = [f.Area for f in faces]
        area, got = float(sum(areas)), float(shape.Area)
        # one Gauss rule per face: 1e-5..1e-4 off on faces with many knot spans, recomputed on
        # the sewn edges; a badly trimmed face loses more than half the smallest face
        if abs(got - area) > min(AREA_TOLERANCE * area, 0.5 * min(areas)):
            raise CageError(f"B-rep: the sewn shape has area {got:.9g}, its {len(faces)} "
                            f"patches {area:.9g}: sewing lost faces")
    t2 = time.perf_counter()
    info = dict(patches=len(faces), faces=len(shape.Faces), edges=len(shape.Edges),
                shells=len(shells), closed=bool(closed), type=shape.ShapeType,
                pieces=len(parts), solids=sum(1 for p in parts if p.ShapeType == "Solid"),
                valid=bool(shape.isValid()), surfaces_s=t1 - t0, sew_s=t2 - t1,
                tolerance=tol)
    return shape, info


def build_shape(cage, scheme="catmull-clark", depth=3, tolerance=None, solid=True, report=False,
                progress=None):
    """``(shape, info)``: the limit surface of ``cage`` as a valid B-rep (see the module docstring).

    ``info`` has counts, times, the patch summary and the spoke continuity measured on the patches
    (numpy, along every smooth spoke of every extraordinary point, where the only G1 defect is):
    ``max_gap`` (relative to the cage size, all spokes), ``max_angle`` in degrees over *smooth*
    extraordinary vertices only, ``crease_max_angle`` over those on creases (their sectors' tangent
    planes are fitted), ``cone_points``. ``report=True`` adds :func:`continuity_report` of the
    B-rep (every shared edge, evaluated by OCCT, creases included; seconds on big shapes) as
    ``info["report"]``, the area check of the sewn shape, and per extraordinary vertex the
    deviation of its corner cells from the limit surface inside them
    (:func:`~..core.bspline_patches.corner_deviation`): ``info["corners"]`` ``{vertex: {kind,
    deviation (relative to the size), angle (degrees)}}``, ``max_deviation`` and
    ``max_corner_angle`` (smooth vertices). ``progress(done, total)`` is called along the way and
    may raise ``Cancelled`` (see :mod:`.progress`)."""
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
    shape, info = shape_from_patches(ps, tolerance, solid, check_area=report,
                                     progress=stage(45, 50) if stage else None)
    sc = bp.spoke_continuity(ps)
    size = max(cage.bounding_size(), 1e-300)
    smooth = [(g, a) for g, a, kind in sc.values() if kind == "smooth"]
    crease = [a for g, a, kind in sc.values() if kind == "crease"]
    if report:
        rep = continuity_report(shape)
        info["report"] = {k: v for k, v in rep.items() if k != "edges"}
        cd = bp.corner_deviation(ps)
        info["corners"] = {(v if isinstance(v, tuple) else int(v)): dict(kind=k, deviation=d,
                                                                          angle=a)
                           for v, (d, a, k) in cd.items()}
        info["max_deviation"] = max([d for d, _, _ in cd.values()], default=0.0)
        info["max_corner_angle"] = max([a for _, a, k in cd.values() if k == "smooth"],
                                       default=0.0)
    info.update(cage_faces=cage.n_faces, patches_s=t1 - t0, total_s=time.perf_counter() - t0,
                summary=ps.summary(), irregular_vertices=len(ps.irregular_vertices),
                max_gap=max([x[0] for x in sc.values()] +
                            ([info["report"]["max_gap"]] if report else []), default=0.0) / size,
                max_angle=max([a for _, a in smooth], default=0.0),
                crease_max_angle=max(crease, default=0.0),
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
    """Write ``shape`` to ``path`` as STEP, IGES or BREP (chosen by the extension), atomically:
    OCCT writes a temporary file in the same folder, renamed over ``path`` when it succeeded
    (:func:`..core.files.atomic_path`). A missing folder or a null shape: :class:`CageError`."""
    from ..core.files import atomic_path
    path = str(path)
    ext = path.rsplit(".", 1)[-1].lower()
    kind = EXPORT_FORMATS.get(ext)
    if kind is None:
        raise ValueError(f"export to .{ext} is not supported; use .step/.stp, .iges/.igs or "
                         f".brep/.brp")
    if shape is None or shape.isNull():
        raise CageError(f"{path}: nothing to export (the shape is empty; recompute the feature)")
    with atomic_path(path) as tmp:
        try:
            if kind == "step":
                shape.exportStep(tmp)
            elif kind == "iges":
                shape.exportIges(tmp)
            else:
                shape.exportBrep(tmp)
        except Exception as exc:                # OCCT: "Writing of STEP failed" and the like
            raise CageError(f"{path}: {kind.upper()} export failed: {exc}") from None
    return path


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
