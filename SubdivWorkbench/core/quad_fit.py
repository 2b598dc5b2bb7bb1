"""B-spline faces fitted to a primal quad scheme's limit (Catmull-Clark, cubic NURSS) where no exact
patches exist: NURSS with unequal intervals around an extraordinary vertex or intervals that do
not form a tensor-product grid (which :mod:`.bspline_patches` refuses).

One level of the scheme makes every face a quad (knots carried); each such base face becomes a
clamped uniform bicubic with ``n = 2^r`` spans each way, fitted by least squares to the core's
exact limit points on its dyadic grid (face-local parameters ``(i / N, j / N)``, the child
ordering of :func:`.topology.refine_primal`). As for Loop (:mod:`.loop_patches`): each side is a
1-D fit to the limit points on it with the exact corners (the face on the other side computes the
same curve), spoke legs at smooth vertices lie in the exact tangent plane, samples near an
extraordinary corner are reparameterised by its eigenvalue, faces are refined (neighbours within
one level) until the distance and normal angle at the limit points one level finer are within
the tolerances, up to the budget; the report says what was achieved.
"""

import numpy as np

from .bspline_patches import basis_matrix
from .errors import CageError
from .loop_patches import (DEGREE, SMOOTHING, FittedPatch, FittedSet, _angle,
                           _second_differences, graded_report, raise_levels, refine_1d,
                           uniform_knots)

PRIMAL = ("catmull-clark", "nurss-cubic")


def quad_table(n_faces, level, face_indices):
    """``G`` (n_faces, N+1, N+1): the refined vertex at face-local ``(i, j) / N`` of each base quad
    (corners 0, 1, 2, 3 at (0,0), (N,0), (N,N), (0,N)); child face ``4 f + k`` of face f is
    ``c_k, E(c_k c_k+1), F, E(c_k-1 c_k)``."""
    N = 1 << level
    root = np.arange(n_faces)
    corners = np.array([[0, 0], [N, 0], [N, N], [0, N]], dtype=np.int64)
    xy = np.broadcast_to(corners, (n_faces, 4, 2)).copy()
    for _ in range(level):
        c = [xy[:, k] for k in range(4)]
        centre = (c[0] + c[2]) // 2
        new = np.empty((len(root), 4, 4, 2), dtype=np.int64)
        for k in range(4):
            new[:, k] = np.stack([c[k], (c[k] + c[(k + 1) % 4]) // 2, centre,
                                  (c[k] + c[(k - 1) % 4]) // 2], axis=1)
        xy = new.reshape(-1, 4, 2)
        root = np.repeat(root, 4)
    fi = np.asarray(face_indices).reshape(-1, 4)
    if len(fi) != len(root):
        raise CageError("quad fit: refined faces do not follow the quad split")
    G = np.full((n_faces, N + 1, N + 1), -1, dtype=np.int64)
    G[np.repeat(root, 4), xy[:, :, 0].ravel(), xy[:, :, 1].ravel()] = fi.ravel()
    return G


def cc_exponent(valence):
    """``log2(1 / lambda)``, lambda Catmull-Clark's subdominant eigenvalue at valence n."""
    n = np.maximum(np.asarray(valence, dtype=float), 3)
    c = np.cos(2 * np.pi / n)
    lam = (5 + c + np.cos(np.pi / n) * np.sqrt(2 * (9 + c))) / 16
    return np.log2(1.0 / lam)


def _reparam(s, t, a0, a2):
    """Samples near extraordinary corners 0 (s = t = 0) and 2 (s = t = 1): the Loop module's
    blend at each, identity on the sides away from it."""
    if a0 != 1.0:
        s, t = s ** (a0 + (1 - a0) * t), t ** (a0 + (1 - a0) * s)
    if a2 != 1.0:
        u, v = 1 - s, 1 - t
        u, v = u ** (a2 + (1 - a2) * v), v ** (a2 + (1 - a2) * u)
        s, t = 1 - u, 1 - v
    return s, t


class _Ops:
    def __init__(self, n, N, a0, a2):
        p = n + 3
        knots = uniform_knots(n)
        i, j = np.meshgrid(np.arange(N + 1), np.arange(N + 1), indexing="ij")
        s, t = _reparam(i.ravel() / N, j.ravel() / N, a0, a2)
        self.ij = (i.ravel(), j.ravel())
        Bs, Bt = basis_matrix(knots, DEGREE, s), basis_matrix(knots, DEGREE, t)
        D = (Bs[:, :, None] * Bt[:, None, :]).reshape(len(s), p * p)
        inner = np.zeros((p, p), dtype=bool)
        inner[1:-1, 1:-1] = True
        R = []
        for a in range(p - 2):
            for b in range(p):
                for (x0, y0), (dx, dy) in (((a, b), (1, 0)), ((b, a), (0, 1))):
                    row = np.zeros((p, p))
                    for m, c in enumerate((1.0, -2.0, 1.0)):
                        row[x0 + m * dx, y0 + m * dy] = c
                    R.append(row.ravel())
        R = SMOOTHING * np.array(R)
        A = np.vstack([D[:, inner.ravel()], R[:, inner.ravel()]])
        F = np.vstack([D[:, ~inner.ravel()], R[:, ~inner.ravel()]])
        pinv = np.linalg.pinv(A)
        self.fit_X = pinv[:, :len(s)]
        self.fit_F = -pinv @ F
        self.inner = inner
        self.m = len(s)


_OPS = {}


def _ops(n, N, a0, a2):
    key = (n, N, a0, a2)
    if key not in _OPS:
        _OPS[key] = _Ops(n, N, a0, a2)
    return _OPS[key]


def _edge_ops(n, N, alpha):
    """(interior-from-samples, interior-from-ends) of the 1-D side fit, samples at ``(l/N)^a``."""
    key = ("edge", n, N, alpha)
    if key not in _OPS:
        p = n + 3
        w = (np.arange(N + 1) / N) ** alpha
        B = basis_matrix(uniform_knots(n), DEGREE, w)
        R = SMOOTHING * _second_differences(p)
        A = np.vstack([B[1:-1, 1:-1], R[:, 1:-1]])
        pinv = np.linalg.pinv(A)
        ends = np.vstack([B[1:-1][:, [0, -1]], R[:, [0, -1]]])
        _OPS[key] = (pinv[:, :N - 1], -pinv @ ends)
    return _OPS[key]


def _side_points(G, k, N):
    """Grid indices of side k (from corner k to corner k+1)."""
    l = np.arange(N + 1)
    if k == 0:
        return l, 0 * l
    if k == 1:
        return N + 0 * l, l
    if k == 2:
        return N - l, N + 0 * l
    return 0 * l, N - l


def _boundary_slots(p):
    """Pole (a, b) of side k at position m (from corner k)."""
    m = np.arange(p)
    return [(m, 0 * m), (p - 1 + 0 * m, m), (p - 1 - m, p - 1 + 0 * m), (0 * m, p - 1 - m)]


def _neighbours(base):
    fi = base.face_indices.reshape(-1, 4)
    a = fi.ravel()
    b = np.roll(fi, -1, axis=1).ravel()
    key = np.minimum(a, b) * (base.n_vertices + 1) + np.maximum(a, b)
    order = np.argsort(key, kind="stable")
    ks = key[order]
    nb = np.full(len(a), -1, dtype=np.int64)
    same = np.flatnonzero(ks[1:] == ks[:-1])
    nb[order[same]] = order[same + 1] // 4
    nb[order[same + 1]] = order[same] // 4
    return nb.reshape(-1, 4)


def fit_faces(P, NRM, G, N, levels, A, nb, smooth_v, fi, subset=None, overrides=None):
    """``[(r, a0, a2, faces, poles (F, p, p, 3))]`` fitted on grid ``G`` (the faces of ``subset``,
    default all). ``overrides`` ``{(face, side): (n, poles (n + 3, 3))}``: side curves (from corner
    k to k+1) taken as given, refined to the face's spans: halves of a coarser neighbour's side
    (graded regions, :func:`fit_quads`)."""
    out = []
    ids = np.arange(len(levels)) if subset is None else np.flatnonzero(subset)
    if not len(ids):
        return out
    overrides = overrides or {}
    keys = np.column_stack([levels[ids], A[ids, 0], A[ids, 2]])
    uniq, inv = np.unique(keys, axis=0, return_inverse=True)
    inv = np.asarray(inv).ravel()
    for g, (r, a0, a2) in enumerate(uniq):
        faces = ids[inv == g]
        r = int(r)
        n = 1 << r
        p = n + 3
        op = _ops(n, N, float(a0), float(a2))
        GF = G[faces]
        poles = np.zeros((len(faces), p, p, 3))
        slots = _boundary_slots(p)
        for k in range(4):
            gi, gj = _side_points(G, k, N)
            pts = P[GF[:, gi, gj]]                               # from corner k to k+1
            # the side's parameter runs from its extraordinary end: corner 0 or 2 of this face
            a_start = A[faces, k]
            a_end = A[faces, (k + 1) % 4]
            flip = a_end != 1.0
            pts = np.where(flip[:, None, None], pts[:, ::-1], pts)
            alpha = np.where(flip, a_end, a_start)
            nbr = nb[faces, k]
            r_e = np.where(nbr >= 0, np.minimum(levels[np.maximum(nbr, 0)], r), r)
            curve = np.empty((len(faces), p, 3))
            for re, al in {(int(x), float(y)) for x, y in zip(r_e, alpha)}:
                sel = np.flatnonzero((r_e == re) & (alpha == al))
                EX, EE = _edge_ops(1 << re, N, al)
                ends = pts[sel][:, [0, -1]]
                mid = np.einsum("pi,tic->tpc", EX, pts[sel][:, 1:-1]) + \
                    np.einsum("pe,tec->tpc", EE, ends)
                c = np.concatenate([ends[:, :1], mid, ends[:, 1:]], axis=1)
                # spoke legs in the exact tangent plane at smooth vertices (both ends)
                for e, leg in ((0, 1), (-1, -2)):
                    vv = fi[faces[sel], (k + (0 if e == 0 else 1)) % 4]
                    vv = np.where(flip[sel], fi[faces[sel], (k + (1 if e == 0 else 0)) % 4], vv)
                    at = GF[sel, gi[0], gj[0]] if e == 0 else GF[sel, gi[-1], gj[-1]]
                    at = np.where(flip[sel], GF[sel, gi[-1], gj[-1]] if e == 0 else
                                  GF[sel, gi[0], gj[0]], at)
                    nv = NRM[at] * smooth_v[vv][:, None]
                    d = c[:, leg] - c[:, e]
                    c[:, leg] -= np.einsum("tc,tc->t", d, nv)[:, None] * nv
                if re != r:
                    c = np.einsum("ij,tjc->tic", refine_1d(1 << re, n), c)
                curve[sel] = c
            curve = np.where(flip[:, None, None], curve[:, ::-1], curve)
            if overrides:
                for q, f in enumerate(faces.tolist()):
                    got = overrides.get((f, k))
                    if got is not None:
                        m, c = got
                        curve[q] = c if m == n else refine_1d(m, n) @ c
            a, b = slots[k]
            poles[:, a, b] = curve
        X = P[GF[:, op.ij[0], op.ij[1]]]
        fixed = poles[:, ~op.inner]
        poles[:, op.inner] = np.einsum("ui,tic->tuc", op.fit_X, X) + \
            np.einsum("uf,tfc->tuc", op.fit_F, fixed)
        out.append((r, float(a0), float(a2), faces, poles))
    return out


def _measure(groups, Pc, NRMc, Gc, Nc, skip):
    nf = len(Gc)
    dev, ang = np.zeros(nf), np.zeros(nf)
    vids, nrms, owners = [], [], []
    i, j = np.meshgrid(np.arange(Nc + 1), np.arange(Nc + 1), indexing="ij")
    i, j = i.ravel(), j.ravel()
    for r, a0, a2, faces, poles in groups:
        s, t = _reparam(i / Nc, j / Nc, a0, a2)
        kn = uniform_knots(1 << r)
        Bs, Bt = basis_matrix(kn, DEGREE, s), basis_matrix(kn, DEGREE, t)
        dBs, dBt = basis_matrix(kn, DEGREE, s, 1), basis_matrix(kn, DEGREE, t, 1)
        flat = poles.reshape(len(faces), -1, 3)
        m = len(s)
        X = np.matmul((Bs[:, :, None] * Bt[:, None, :]).reshape(m, -1), flat)
        Su = np.matmul((dBs[:, :, None] * Bt[:, None, :]).reshape(m, -1), flat)
        Sv = np.matmul((Bs[:, :, None] * dBt[:, None, :]).reshape(m, -1), flat)
        nrm = np.cross(Su, Sv)
        vid = Gc[faces][:, i, j]
        dev[faces] = np.linalg.norm(X - Pc[vid], axis=-1).max(axis=1)
        ok = ~skip[vid]
        a = np.where(ok, _angle(nrm, NRMc[vid]), 0.0)
        ang[faces] = a.max(axis=1)
        vids.append(vid[ok])
        nrms.append(nrm[ok])
        owners.append(np.broadcast_to(faces[:, None], vid.shape)[ok])
    vid, nrm, own = np.concatenate(vids), np.concatenate(nrms), np.concatenate(owners)
    _, first, inv = np.unique(vid, return_index=True, return_inverse=True)
    g1 = _angle(nrm, nrm[first][inv])
    tg = np.zeros(nf)
    np.maximum.at(tg, own, g1)
    np.maximum.at(tg, own[first][inv], g1)
    return dev, ang, tg


class _QLevel:
    """One level of the quad fit: a quad cage (one level below the input, or a cropped
    refinement of the regions around extraordinary vertices), its exact limit points and normals
    on the check grid, and the per-face data (see :func:`fit_quads`)."""

    def __init__(self, base, scheme, fit_level, root):
        from . import subdivide
        from .schemes._sharp import effective_edge_sharpness, effective_vertex_sharpness
        self.cage, self.root = base, root
        check = fit_level + 1
        fine = subdivide(base, scheme, check, limit=True)
        self.Gc = quad_table(base.n_faces, check, fine.face_indices)
        self.G = self.Gc[:, ::2, ::2]
        self.N, self.Nc = 1 << fit_level, 1 << check
        self.P = np.asarray(fine.points, float)
        self.NRM = np.asarray(fine.normals, float)
        self.fi = base.face_indices.reshape(-1, 4)
        special = np.zeros(base.n_vertices, dtype=bool)
        sharp = np.asarray(effective_edge_sharpness(base)) > 0
        special[base.edges[sharp].ravel()] = True
        special |= np.asarray(effective_vertex_sharpness(base)) > 0
        special |= np.asarray(base.topology.boundary_vertex_mask)
        alpha = np.where(special, 1.0, np.round(cc_exponent(base.valence), 6))
        self.A = alpha[self.fi]
        self.A[:, [1, 3]] = 1.0              # edge points of the first level: valence 4
        self.smooth_v = (~special).astype(float)
        self.graded = ~special & (np.asarray(base.valence) != 4)
        # normals are one-sided on creases: not checked at limit points on sharp vertices/edges
        skip = np.zeros(len(self.P), dtype=bool)
        hard = np.asarray(effective_edge_sharpness(fine)) >= 10
        hard &= ~fine.topology.boundary_edge_mask
        skip[fine.edges[hard].ravel()] = True
        skip[np.asarray(effective_vertex_sharpness(fine)) >= 10] = True
        if scheme == "nurss-cubic":        # zero intervals: C1 ridges / C0 creases along edges
            skip[fine.edges[fine.edge_knot() <= 0].ravel()] = True
        t = base.topology
        skip[np.flatnonzero(t.boundary_vertex_mask & (t.vertex_face_count == 1))] = True
        self.skip = skip
        self.nb = _neighbours(base)
        self.keep = ~np.asarray(base.face_holes, dtype=bool)


def _qrounds(d, cand, levels, overrides, tol, angular_tolerance, max_level):
    """Fit the faces ``cand`` of level ``d``, raising the spans of those out of tolerance
    (neighbours within one level) up to ``max_level``. The corners of overridden sides take the
    coarse curve's ends (the middle of a coarse side is the curve's point there, not the exact
    limit point), so that the sides the children fit from them start at the same point."""
    levels = levels.copy()
    P_fit = d.P
    if overrides:
        P_fit = d.P.copy()
        for (f, k), (_m, c) in overrides.items():
            gi, gj = _side_points(None, k, d.N)
            P_fit[d.G[f, gi[0], gj[0]]] = c[0]
            P_fit[d.G[f, gi[-1], gj[-1]]] = c[-1]
    rounds = 0
    while True:
        rounds += 1
        groups = fit_faces(P_fit, d.NRM, d.G, d.N, levels, d.A, d.nb, d.smooth_v, d.fi,
                           subset=cand, overrides=overrides)
        dev, ang, g1 = _measure(groups, d.P, d.NRM, d.Gc, d.Nc, d.skip)
        dev[~cand], ang[~cand], g1[~cand] = 0, 0, 0
        bad = (dev > tol) | (np.maximum(ang, g1) > angular_tolerance)
        bad &= cand & (levels < max_level)
        if not bad.any():
            return groups, dev, ang, g1, levels, rounds
        raise_levels(levels, bad, cand, d.nb)


def _qcrop(cage, faces, rings):
    from .loop_patches import _crop
    return _crop(cage, faces, rings, k=4)


def _qcross(d, groups, fitted, active):
    """Side curves of fitted faces along active neighbours, cut in two: rows ``(start, end, n,
    poles)`` in both directions, keyed by the exact limit points at the child side's ends."""
    from .loop_patches import _split_half
    out = []
    N = d.N
    for r, _a0, _a2, faces, poles in groups:
        n = 1 << r
        p = n + 3
        slots = _boundary_slots(p)
        for q, f in enumerate(faces.tolist()):
            if not fitted[f]:
                continue
            for k in range(4):
                nbr = d.nb[f, k]
                if nbr < 0 or not active[nbr]:
                    continue
                gi, gj = _side_points(None, k, N)
                v0, vm, v1 = d.G[f, gi[[0, N // 2, N]], gj[[0, N // 2, N]]]
                a, b = slots[k]
                c = poles[q, a, b]
                (m, left), (_, right) = _split_half(n, c)      # right: from the end back
                for s0, s1, cc in ((v0, vm, left), (v1, vm, right)):
                    out.append((d.P[s0], d.P[s1], m, cc))
                    out.append((d.P[s1], d.P[s0], m, cc[::-1].copy()))
    return out


def _qmatch(d, cand, rows, eps):
    from scipy.spatial import cKDTree
    if not rows:
        return {}
    tree = cKDTree(np.array([np.concatenate([a, b]) for a, b, _, _ in rows]))
    faces = np.flatnonzero(cand)
    out = {}
    for k in range(4):
        gi, gj = _side_points(None, k, d.N)
        q = np.concatenate([d.P[d.G[faces, gi[0], gj[0]]], d.P[d.G[faces, gi[-1], gj[-1]]]],
                           axis=1)
        dist, idx = tree.query(q, distance_upper_bound=eps)
        for f, ok, i in zip(faces.tolist(), np.isfinite(dist), idx.tolist()):
            if ok:
                out[(f, k)] = rows[i][2:]
    return out


def _qside_samples(d, groups, fitted):
    i, j = np.meshgrid(np.arange(d.Nc + 1), np.arange(d.Nc + 1), indexing="ij")
    i, j = i.ravel(), j.ravel()
    side = (i == 0) | (j == 0) | (i == d.Nc) | (j == d.Nc)
    i, j = i[side], j[side]
    pts, nrms = [], []
    for r, a0, a2, faces, poles in groups:
        faces_f = faces[fitted[faces]]
        if not len(faces_f):
            continue
        s, t = _reparam(i / d.Nc, j / d.Nc, a0, a2)
        kn = uniform_knots(1 << r)
        Bs, Bt = basis_matrix(kn, DEGREE, s), basis_matrix(kn, DEGREE, t)
        dBs, dBt = basis_matrix(kn, DEGREE, s, 1), basis_matrix(kn, DEGREE, t, 1)
        flat = poles[fitted[faces]].reshape(len(faces_f), -1, 3)
        m = len(s)
        Su = np.matmul((dBs[:, :, None] * Bt[:, None, :]).reshape(m, -1), flat)
        Sv = np.matmul((Bs[:, :, None] * dBt[:, None, :]).reshape(m, -1), flat)
        vid = d.Gc[faces_f][:, i, j]
        ok = ~d.skip[vid]
        pts.append(d.P[vid][ok])
        nrms.append(np.cross(Su, Sv)[ok])
    return pts, nrms


#: most levels of local refinement at an extraordinary vertex
MAX_GRADE = 9
CROP_RINGS = 3


def fit_quads(cage, scheme="nurss-cubic", tolerance=None, angular_tolerance=0.5, max_level=1,
              max_grade=MAX_GRADE, grade_level=1):
    """:class:`.loop_patches.FittedSet` of bicubic faces fitted to the limit of ``cage`` under a
    primal quad scheme (module docstring); ``max_level`` bounds the spans (``2^max_level``).

    Graded regions (as for Loop, :func:`.loop_patches.fit_loop`): where the faces around a smooth
    extraordinary vertex stay out of tolerance, they are refined by the scheme's rules (knots
    carried) in a cropped copy, up to ``max_grade`` times: the three children away from the
    vertex are fitted at the next level (spans up to ``2^grade_level``), the one at the vertex
    goes on; a coarse face's side along a refined neighbour is cut in two by knot insertion and
    given to the two children there (C0, T-junctions that sewing cuts)."""

    from . import subdivide
    from .loop_patches import _next_level, refine_set
    if scheme not in PRIMAL:
        raise CageError(f"fitted quad faces are for {', '.join(PRIMAL)}, not {scheme}")
    size = max(cage.bounding_size(), 1e-300)
    tol = 1e-4 * size if tolerance is None else float(tolerance)
    base = subdivide(cage, scheme, 1)
    fit_level = max(4, max_level + 3)
    d = _QLevel(base, scheme, fit_level, np.arange(base.n_faces))
    nf = base.n_faces
    cand = d.keep.copy()
    groups, dev, ang, g1, levels0, rounds = _qrounds(
        d, cand, np.zeros(nf, dtype=np.int64), {}, tol, angular_tolerance, max_level)
    bad = cand & ((dev > tol) | (np.maximum(ang, g1) > angular_tolerance))
    active, grade = refine_set(d.fi, d.nb, d.graded, cand, bad & (max_grade > 0), ang,
                               angular_tolerance / 2)
    done = [(d, groups, cand & ~active, dev, ang, g1)]
    gfit = grade_level + 2             # 4 samples a span per side, 8 at the check
    j = 0
    while active.any():
        j += 1
        rows = _qcross(d, groups, cand & ~active, active)
        sub, fmap = _qcrop(d.cage, active, CROP_RINGS)
        kept = fmap >= 0
        sroot = np.empty(sub.n_faces, dtype=np.int64)
        sroot[fmap[kept]] = d.root[kept]
        sact = np.zeros(sub.n_faces, dtype=bool)
        sact[fmap[active]] = True
        ref = subdivide(sub, scheme, 1)
        croot, ccand = np.repeat(sroot, 4), np.repeat(sact, 4)
        nxt, fmap2 = _qcrop(ref, ccand, CROP_RINGS)
        kept2 = fmap2 >= 0
        root2 = np.empty(nxt.n_faces, dtype=np.int64)
        root2[fmap2[kept2]] = croot[kept2]
        cand2 = np.zeros(nxt.n_faces, dtype=bool)
        cand2[fmap2[ccand]] = True
        d2 = _next_level(lambda: _QLevel(nxt, scheme, gfit, root2), nxt.n_faces, gfit)
        if d2 is None:                 # over the budget: the last level's faces all kept
            done[-1] = (d, groups, cand, dev, ang, g1)
            break
        d, cand = d2, cand2 & d2.keep
        ov = _qmatch(d, cand, rows, 1e-9 * size)
        lv = np.zeros(nxt.n_faces, dtype=np.int64)
        for (f, _k), (m, _c) in ov.items():
            lv[f] = max(lv[f], int(np.log2(m)))
        groups, dev, ang, g1, lv, rr = _qrounds(d, cand, lv, ov, tol, angular_tolerance,
                                                max(grade_level, int(lv.max(initial=0))))
        rounds += rr
        bad = cand & ((dev > tol) | (np.maximum(ang, g1) > angular_tolerance))
        active, _ = refine_set(d.fi, d.nb, d.graded, cand, bad & (j < max_grade), ang,
                               angular_tolerance / 2)
        done.append((d, groups, cand & ~active, dev, ang, g1))
    def patches_of(g, dl, grp, fitted):
        return [FittedPatch(poles[q], kn, kn, triangle=int(dl.root[f]), corner=-1, grade=g)
                for r, _a0, _a2, faces, poles in grp for kn in [uniform_knots(1 << r)]
                for q, f in enumerate(faces.tolist()) if fitted[f]]

    patches, rep = graded_report(done, nf, size, patches_of, _qside_samples, levels0,
                                 fit_level, fit_level + 2, tol, angular_tolerance, rounds, grade)
    return FittedSet(patches, scheme, cage, rep)
