"""B-spline faces fitted to the Loop limit surface (quartic box spline), within a tolerance.

The Loop limit has no exact tensor-product form, so each cage triangle is split into three quads
(corner ``c_k``, the midpoint of edge ``k k+1``, the centroid, the midpoint of edge ``k-1 k``) and
each quad becomes a clamped uniform bicubic B-spline with ``n = 2^r`` spans each way, fitted by
least squares to the exact limit points of the core (``subdivide(..., limit=True)``) at the dyadic
barycentric points of the triangle.

Parameterisation: the quad at corner 0 of a triangle is the bilinear map of its four corners in
barycentric coordinates, ``b(s, t) = (1-s)(1-t) A + s(1-t) M01 + s t C + (1-s) t M02``; the other
two are the same with the corners relabelled cyclically, so every quad of every triangle sees the
same sample layout and one least-squares operator fits them all (vectorised over triangles).

Continuity:

- C0 on cage edges: each half of a cage edge is a 1-D clamped cubic fit to the limit points on
  that half, interpolating the exact limit points at the cage vertex and at the edge midpoint. Both
  triangles at an edge see the same samples with the same parameter (the distance from the cage
  vertex), so they compute the same curve; a triangle at a finer level ``r`` takes its
  neighbour's coarser curve by knot insertion (the edge is fitted at the smaller level).
- C0 inside a triangle: the three quads are fitted together, sharing the poles of their inner
  edges and of the centroid.
- G1: not imposed; the fit is refined (``r`` raised per triangle, and its neighbours kept within
  one level) until the normals of the fitted faces are within the angular tolerance of the exact
  limit normals, on both sides of every edge.

The measures (:func:`fit_loop`) are taken against the limit points and normals of one level finer
than the fit used (half the sample spacing), so half of the points checked were never fitted.
"""

from dataclasses import dataclass, field

import numpy as np

from .bspline_patches import basis_matrix
from .errors import CageError

DEGREE = 3


@dataclass
class FittedPatch:
    """One fitted bicubic face: ``poles`` (nu, nv, 3), clamped ``uknots``/``vknots`` on [0, 1]."""
    poles: np.ndarray
    uknots: np.ndarray
    vknots: np.ndarray
    degree: tuple = (DEGREE, DEGREE)
    triangle: int = -1
    corner: int = -1
    grade: int = 0

    def mults(self):
        from .bspline_patches import unique_knots
        return unique_knots(self.uknots), unique_knots(self.vknots)

    def evaluate(self, u, v, du=0, dv=0):
        Bu = basis_matrix(self.uknots, self.degree[0], u, du)
        Bv = basis_matrix(self.vknots, self.degree[1], v, dv)
        return np.einsum("ki,ijc,kj->kc", Bu, self.poles, Bv)


@dataclass
class FitReport:
    """Achieved maxima (``max_dev`` absolute, ``max_angle`` degrees to the limit normals,
    ``max_g1`` degrees between the faces on both sides of smooth edges) and per triangle
    ``tri_dev``, ``tri_angle``, ``levels``; ``check_level`` the level of the limit points used."""
    max_dev: float
    max_angle: float
    max_g1: float
    tri_dev: np.ndarray
    tri_angle: np.ndarray
    levels: np.ndarray
    fit_level: int
    check_level: int
    tolerance: float
    angular_tolerance: float
    rounds: int = 0
    extra: dict = field(default_factory=dict)

    @property
    def within(self):
        return self.max_dev <= self.tolerance and max(self.max_angle, self.max_g1) <= \
            self.angular_tolerance


@dataclass
class FittedSet:
    patches: list
    scheme: str
    base: object
    report: FitReport

    def summary(self):
        r = self.report
        return {"faces": len(self.patches), "fitted": len(self.patches), "exact": 0,
                "max_dev": r.max_dev, "max_angle": r.max_angle, "max_g1": r.max_g1}


# ---- the dyadic barycentric grid of every cage triangle ----------------------------------------
def bary_table(n_faces, level, face_indices):
    """``G`` (n_faces, N+1, N+1), ``N = 2^level``: the refined vertex at barycentric point
    ``(N - i - j, i, j) / N`` of cage triangle f (corner order of the face), -1 outside.

    Follows the face order of :func:`.schemes.loop.refine_loop`: child face ``h`` (= 3 f + k) is
    ``c_k, E(c_k c_k+1), E(c_k-1 c_k)``, child ``3 n_f + f`` the middle one."""
    N = 1 << level
    root = np.arange(n_faces)
    bary = np.broadcast_to(np.eye(3, dtype=np.int64) * N, (n_faces, 3, 3)).copy()
    for _ in range(level):
        nf = len(root)
        c0, c1, c2 = bary[:, 0], bary[:, 1], bary[:, 2]
        m01, m12, m20 = (c0 + c1) // 2, (c1 + c2) // 2, (c2 + c0) // 2
        new = np.empty((4 * nf, 3, 3), dtype=np.int64)
        corner = new[:3 * nf].reshape(nf, 3, 3, 3)
        corner[:, 0] = np.stack([c0, m01, m20], axis=1)
        corner[:, 1] = np.stack([c1, m12, m01], axis=1)
        corner[:, 2] = np.stack([c2, m20, m12], axis=1)
        new[3 * nf:] = np.stack([m01, m12, m20], axis=1)
        bary = new
        root = np.concatenate([np.repeat(root, 3), root])
    fi = np.asarray(face_indices).reshape(-1, 3)
    if len(fi) != len(root):
        raise CageError("Loop B-rep: refined faces do not follow the 1-to-4 split")
    G = np.full((n_faces, N + 1, N + 1), -1, dtype=np.int64)
    G[np.repeat(root, 3), bary[:, :, 1].ravel(), bary[:, :, 2].ravel()] = fi.ravel()
    return G


def quad_samples(N):
    """Grid points of the quad at corner 0 (``b0 >= b1, b2``): local ``(l1, l2)`` (``b = (N - l1 -
    l2, l1, l2) / N``) and their quad parameters ``(s, t)``."""
    l1, l2 = np.meshgrid(np.arange(N + 1), np.arange(N + 1), indexing="ij")
    l1, l2 = l1.ravel(), l2.ravel()
    l0 = N - l1 - l2
    keep = (l0 >= l1) & (l0 >= l2)
    l1, l2 = l1[keep], l2[keep]
    s, t = quad_params(l1 / N, l2 / N)
    return l1, l2, s, t


def quad_params(b1, b2):
    """Inverse of the bilinear map of the corner-0 quad: ``(s, t)`` of barycentric ``b1, b2``."""
    c = 1.0 - 2.0 * (b1 + b2) / 3.0
    disc = np.maximum(c * c - 16.0 * b1 * b2 / 9.0, 0.0)
    q = (c - np.sqrt(disc)) * 4.5
    return np.clip(2 * b1 + q / 3, 0, 1), np.clip(2 * b2 + q / 3, 0, 1)


def _global_index(k, l1, l2, N):
    """Global ``(i, j)`` (``b1, b2`` times N) of the local point ``(l1, l2)`` of the quad at
    corner k."""
    l0 = N - l1 - l2
    if k == 0:
        return l1, l2
    if k == 1:
        return l0, l1
    return l2, l0


def uniform_knots(n):
    return np.concatenate([[0.0] * DEGREE, np.linspace(0, 1, n + 1), [1.0] * DEGREE])


# ---- the least-squares operators ---------------------------------------------------------------
class _Operators:
    """Fitting operators for ``n`` spans at sample level N, corner exponents ``alphas`` (the
    triangle's three corners, :func:`corner_exponents`; cached)."""

    def __init__(self, n, N, alphas=(1.0, 1.0, 1.0)):
        self.n, self.N = n, N
        p = n + 3
        knots = uniform_knots(n)
        self.knots = knots
        # 1-D: half cage edge, samples at w = 2 l / N, l = 0..N/2; ends interpolated; a small
        # second-difference penalty on the poles keeps the few-sample fits from oscillating
        w = (2.0 * np.arange(N // 2 + 1) / N) ** alphas[0]
        B = basis_matrix(knots, DEGREE, w)
        R = _second_differences(p)
        lam = SMOOTHING
        A = np.vstack([B[1:-1, 1:-1], lam * R[:, 1:-1]])
        pinv = np.linalg.pinv(A)
        nd = len(w) - 2
        ends = np.vstack([B[1:-1][:, [0, -1]], lam * R[:, [0, -1]]])
        self.edge_X = pinv[:, :nd]                           # (p-2, N/2-1)
        self.edge_ends = -pinv @ ends                         # (p-2, 2)
        # 2-D joint fit of the three quads of a triangle
        l1, l2, s0, t0 = quad_samples(N)
        self.l1, self.l2 = l1, l2
        m = len(s0)
        Ds = []
        for k in range(3):
            s, t = reparam(s0, t0, alphas[k])
            Bs, Bt = basis_matrix(knots, DEGREE, s), basis_matrix(knots, DEGREE, t)
            Ds.append(np.einsum("ia,ib->iab", Bs, Bt).reshape(m, p * p))
        # pole ids of every quad: free ids >= 0, fixed ids encoded as -1 - index
        ids = np.empty((3, p, p), dtype=np.int64)
        nfree = 0
        # fixed: per quad k: e0 poles (row b = 0, a = 0..p-1) then e3 poles (a = 0, b = 0..p-1)
        for k in range(3):
            ids[k, :, 0] = -1 - (k * 2 * p + np.arange(p))
            ids[k, 0, :] = -1 - (k * 2 * p + p + np.arange(p))
        c_id = nfree
        nfree += 1
        inner_ids = []
        for k in range(3):                                  # inner edge k: quad k e1 = quad k+1 e2
            inner_ids.append(np.arange(nfree, nfree + p - 2))
            nfree += p - 2
        for k in range(3):
            ids[k, p - 1, 1:p - 1] = inner_ids[k]
            ids[k, p - 1, p - 1] = c_id
            ids[(k + 1) % 3, 1:p - 1, p - 1] = inner_ids[k]
            ids[(k + 1) % 3, p - 1, p - 1] = c_id
            inter = np.arange(nfree, nfree + (p - 2) ** 2).reshape(p - 2, p - 2)
            ids[k, 1:p - 1, 1:p - 1] = inter
            nfree += (p - 2) ** 2
        self.ids = ids
        self.nfree, self.nfixed = nfree, 3 * 2 * p
        # rows: the samples of each quad, then the penalty (second differences of the pole net
        # along u and v inside each quad and across each inner edge)
        reg = []
        for k in range(3):
            for a in range(p - 2):
                for b in range(p):
                    reg.append([((k, a, b), 1.0), ((k, a + 1, b), -2.0), ((k, a + 2, b), 1.0)])
                    reg.append([((k, b, a), 1.0), ((k, b, a + 1), -2.0), ((k, b, a + 2), 1.0)])
            if CROSS:
                k1 = (k + 1) % 3
                for b in range(1, p - 1):        # quad k column p-2 | edge | quad k+1 row p-2
                    reg.append([((k, p - 2, b), 1.0), ((k, p - 1, b), -2.0),
                                ((k1, b, p - 2), 1.0)])
        nr = len(reg)
        A = np.zeros((3 * m + nr, nfree))
        F = np.zeros((3 * m + nr, self.nfixed))
        flat = ids.reshape(3, p * p)
        for k in range(3):
            rows = slice(k * m, (k + 1) * m)
            free = flat[k] >= 0
            A[rows][:, flat[k][free]] += Ds[k][:, free]
            F[rows][:, -1 - flat[k][~free]] += Ds[k][:, ~free]
        for r_i, row in enumerate(reg):
            for (k, a, b), c in row:
                i = ids[k, a, b]
                if i >= 0:
                    A[3 * m + r_i, i] += lam * c
                else:
                    F[3 * m + r_i, -1 - i] += lam * c
        pinv = np.linalg.pinv(A)
        self.fit_X = pinv[:, :3 * m]
        self.fit_F = -pinv @ F
        self.m = m


#: weight of the pole-net second differences against the sample rows (unit basis scale)
SMOOTHING = 1e-4
CROSS = False
REPARAM = True


def _second_differences(p):
    R = np.zeros((p - 2, p))
    i = np.arange(p - 2)
    R[i, i], R[i, i + 1], R[i, i + 2] = 1.0, -2.0, 1.0
    return R


_OPS = {}


def operators(n, N, alphas=(1.0, 1.0, 1.0)):
    key = (n, N, tuple(alphas))
    if key not in _OPS:
        _OPS[key] = _Operators(n, N, alphas)
    return _OPS[key]


def reparam(s, t, alpha):
    """Quad parameters of the samples near an extraordinary corner: ``s^(a + (1 - a) t)``,
    ``t^(a + (1 - a) s)``. The limit surface along a spoke of a valence-n vertex moves like
    ``w^a`` in the dyadic parameter ``w`` (``a = log2(1 / lambda)``, lambda the subdominant
    eigenvalue), so a polynomial in ``w`` would have a zero (n = 3) or infinite (n > 6) derivative
    there; the exponent fades to 1 on the two far sides, whose parameters other quads share."""
    if alpha == 1.0:
        return s, t
    return s ** (alpha + (1 - alpha) * t), t ** (alpha + (1 - alpha) * s)


def _smooth_vertices(cage):
    """Interior cage vertices without sharp edges or corner sharpness."""
    from .schemes._sharp import effective_edge_sharpness, effective_vertex_sharpness
    special = np.zeros(cage.n_vertices, dtype=bool)
    sharp = np.asarray(effective_edge_sharpness(cage)) > 0
    special[cage.edges[sharp].ravel()] = True
    special |= np.asarray(effective_vertex_sharpness(cage)) > 0
    special |= np.asarray(cage.topology.boundary_vertex_mask)
    return ~special


def corner_exponents(cage):
    """Per cage vertex: ``log2(1 / lambda)`` of Loop's subdominant eigenvalue ``3/8 + 1/4 cos(2
    pi / n)`` at smooth interior vertices (1 at valence 6), 1 on boundaries, creases and corners;
    rounded to 1e-6 so that triangles share operators."""
    from .schemes._sharp import effective_edge_sharpness, effective_vertex_sharpness
    n = np.asarray(cage.valence, dtype=float)
    lam = 3.0 / 8.0 + 0.25 * np.cos(2 * np.pi / np.maximum(n, 3))
    a = np.log2(1.0 / lam)
    special = np.zeros(cage.n_vertices, dtype=bool)
    sharp = np.asarray(effective_edge_sharpness(cage)) > 0
    special[cage.edges[sharp].ravel()] = True
    special |= np.asarray(effective_vertex_sharpness(cage)) > 0
    special |= np.asarray(cage.topology.boundary_vertex_mask)
    a[special] = 1.0
    if not REPARAM:
        a[:] = 1.0
    return np.round(a, 6)


def refine_1d(n_from, n_to):
    """``T`` with poles on ``n_to`` uniform spans = ``T @`` poles on ``n_from`` (dyadic)."""
    from .bspline_patches import insertion_matrix
    return insertion_matrix(uniform_knots(n_from), uniform_knots(n_to), DEGREE)


# ---- the fit -----------------------------------------------------------------------------------
def _half_edges(cage):
    """Per triangle corner (f, k): the neighbouring triangle across edge (k, k+1), -1 on a
    boundary."""
    fi = cage.face_indices.reshape(-1, 3)
    nf = len(fi)
    a = fi.ravel()
    b = np.roll(fi, -1, axis=1).ravel()
    key = np.minimum(a, b) * (cage.n_vertices + 1) + np.maximum(a, b)
    order = np.argsort(key, kind="stable")
    ks = key[order]
    nb = np.full(3 * nf, -1, dtype=np.int64)
    same = np.flatnonzero(ks[1:] == ks[:-1])
    h1, h2 = order[same], order[same + 1]
    nb[h1] = h2 // 3
    nb[h2] = h1 // 3
    return nb.reshape(nf, 3)


def _groups(levels, A3, subset=None):
    """Triangles (those of ``subset``, default all) grouped by (level, corner exponents):
    ``[(r, alphas, triangle ids)]``."""
    ids = np.arange(len(levels)) if subset is None else np.flatnonzero(subset)
    if not len(ids):
        return []
    keys = np.column_stack([levels[ids].astype(float), A3[ids]])
    uniq, inv = np.unique(keys, axis=0, return_inverse=True)
    inv = np.asarray(inv).ravel()
    return [(int(u[0]), tuple(float(x) for x in u[1:]), ids[inv == g])
            for g, u in enumerate(uniq)]


def fit_triangles(P, G, levels, N, nb, A3, NRM=None, smooth_v=None, fi=None, subset=None,
                  overrides=None):
    """``[(r, alphas, tris, poles (T, 3, p, p, 3))]``: every triangle's (of ``subset``) three quads
    fitted to limit points ``P`` on the sample grid ``G`` (level N); ``A3`` (n_f, 3) corner
    exponents. ``overrides`` ``{(triangle, k, which): (n, poles (n + 3, 3))}``: half-edge curves
    taken as given (refined to the triangle's spans) instead of fitted: the halves of a coarser
    neighbour's edge curve (graded corner regions, :func:`fit_loop`)."""
    out = []
    half = N // 2
    l = np.arange(half + 1)
    overrides = overrides or {}
    for r, alphas, tris in _groups(levels, A3, subset):
        n = 1 << int(r)
        p = n + 3
        op = operators(n, N, alphas)
        # fixed poles: for quad k: e0 = half of edge (k, k+1) from c_k; e3 = half of edge
        # (k-1, k) from c_k
        fixed = np.empty((len(tris), 3, 2, p, 3))
        GT = G[tris]
        for k in range(3):
            for which in (0, 1):
                # local points along e0: (l1 = l, l2 = 0); along e3: (l1 = 0, l2 = l)
                l1, l2 = (l, 0 * l) if which == 0 else (0 * l, l)
                gi, gj = _global_index(k, l1, l2, N)
                pts = P[GT[:, gi, gj]]                              # (T, half+1, 3)
                nbr = nb[tris, k if which == 0 else (k - 1) % 3]
                r_e = np.where(nbr >= 0, np.minimum(levels[np.maximum(nbr, 0)], r), r)
                for re in np.unique(r_e):
                    sel = np.flatnonzero(r_e == re)
                    ne = 1 << int(re)
                    ope = operators(ne, N, (alphas[k], 1.0, 1.0))
                    ends = pts[sel][:, [0, -1]]
                    mid = np.einsum("pi,tic->tpc", ope.edge_X, pts[sel][:, 1:-1]) + \
                        np.einsum("pe,tec->tpc", ope.edge_ends, ends)
                    curve = np.concatenate([ends[:, :1], mid, ends[:, 1:]], axis=1)
                    if NRM is not None:
                        # the spoke's first leg in the exact tangent plane at smooth cage
                        # vertices: every face there has the limit normal at the vertex
                        v = fi[tris[sel], k]
                        nv = NRM[GT[sel, gi[0], gj[0]]] * smooth_v[v][:, None]
                        leg = curve[:, 1] - curve[:, 0]
                        curve[:, 1] -= np.einsum("tc,tc->t", leg, nv)[:, None] * nv
                    if ne != n:
                        curve = np.einsum("ij,tjc->tic", refine_1d(ne, n), curve)
                    fixed[sel, k, which] = curve
                if overrides:
                    for t_i, tri in enumerate(tris.tolist()):
                        got = overrides.get((tri, k, which))
                        if got is not None:
                            n_from, c = got
                            fixed[t_i, k, which] = c if n_from == n else \
                                refine_1d(n_from, n) @ c
        X = np.empty((len(tris), 3 * op.m, 3))
        for k in range(3):
            gi, gj = _global_index(k, op.l1, op.l2, N)
            X[:, k * op.m:(k + 1) * op.m] = P[GT[:, gi, gj]]
        fx = fixed.reshape(len(tris), 3 * 2 * p, 3)
        free = np.einsum("ui,tic->tuc", op.fit_X, X) + np.einsum("uf,tfc->tuc", op.fit_F, fx)
        poles = np.empty((len(tris), 3, p, p, 3))
        ids = op.ids
        for k in range(3):
            fr = ids[k] >= 0
            poles[:, k][:, fr] = free[:, ids[k][fr]]
            poles[:, k][:, ~fr] = fx[:, -1 - ids[k][~fr]]
        out.append((r, alphas, tris, poles))
    return out


def _evaluate_groups(groups, Nc):
    """Fitted points and normals of every triangle's three quads at the check grid ``Nc``:
    ``[(tris, X (T, 3, m, 3), normals (T, 3, m, 3))]`` in the local sample layout."""
    l1, l2, s0, t0 = quad_samples(Nc)
    res = []
    for r, alphas, tris, poles in groups:
        knots = uniform_knots(1 << r)
        X = np.empty((len(tris), 3, len(s0), 3))
        nrm = np.empty_like(X)
        for k in range(3):
            s, t = reparam(s0, t0, alphas[k])
            Bs, Bt = basis_matrix(knots, DEGREE, s), basis_matrix(knots, DEGREE, t)
            dBs, dBt = basis_matrix(knots, DEGREE, s, 1), basis_matrix(knots, DEGREE, t, 1)
            flat = poles[:, k].reshape(len(tris), -1, 3)
            m = len(s)
            X[:, k] = np.matmul((Bs[:, :, None] * Bt[:, None, :]).reshape(m, -1), flat)
            Su = np.matmul((dBs[:, :, None] * Bt[:, None, :]).reshape(m, -1), flat)
            Sv = np.matmul((Bs[:, :, None] * dBt[:, None, :]).reshape(m, -1), flat)
            nrm[:, k] = np.cross(Su, Sv)
        res.append((tris, X, nrm))
    return res, (l1, l2)


def _angle(a, b):
    na = np.linalg.norm(a, axis=-1)
    nb_ = np.linalg.norm(b, axis=-1)
    c = np.einsum("...c,...c->...", a, b) / np.maximum(na * nb_, 1e-300)
    return np.degrees(np.arccos(np.clip(c, -1.0, 1.0)))


def _sharp_samples(cage, Gc, Nc):
    """(n_f, Nc+1, Nc+1) mask of samples where the limit normal is one-sided: on infinitely sharp
    cage edges and at cage vertices on them (corners, crease ends), and on cage boundary vertices
    that are corners."""
    from .schemes._sharp import effective_edge_sharpness, effective_vertex_sharpness
    fi = cage.face_indices.reshape(-1, 3)
    nf = len(fi)
    mask = np.zeros(Gc.shape, dtype=bool)
    sharp = (np.asarray(effective_edge_sharpness(cage)) >= 10) & \
        ~cage.topology.boundary_edge_mask
    corner = np.asarray(effective_vertex_sharpness(cage)) >= 10
    a = fi.ravel()
    b = np.roll(fi, -1, axis=1).ravel()
    e = cage.edge_ids(np.stack([a, b], axis=1)).reshape(nf, 3)
    sh = sharp[e]
    sharp_v = np.zeros(cage.n_vertices, dtype=bool)
    sharp_v[cage.edges[sharp].ravel()] = True
    sharp_v |= corner
    # a boundary vertex with one face (edge-only): both its edges follow one smooth boundary
    # curve, so the faces there are degenerate at that point
    t = cage.topology
    sharp_v |= t.boundary_vertex_mask & (t.vertex_face_count == 1)
    l = np.arange(Nc + 1)
    for k in range(3):
        f = np.flatnonzero(sh[:, k])
        # edge (k, k+1): local points of the quad-0 layout relabelled: b_{k+2} = 0
        gi, gj = _edge_points(k, l, Nc)
        mask[f[:, None], gi[None], gj[None]] = True
    for k, (i, j) in enumerate(((0, 0), (Nc, 0), (0, Nc))):
        f = np.flatnonzero(sharp_v[fi[:, k]])
        mask[f, i, j] = True
    return mask


def _edge_points(k, l, N):
    """Global ``(i, j)`` of the points of edge (k, k+1) at ``b_{k+1} = l / N``."""
    if k == 0:
        return l, 0 * l
    if k == 1:
        return N - l, l
    return 0 * l, N - l


def measure(cage, groups, P_c, N_c, G_c, Ncheck_nrm, nb, skip):
    """Per triangle: max distance to the limit points and max normal angle at the check grid;
    and the G1 angle between the fitted normals of different faces at shared samples."""
    nf = len(G_c)
    res, (l1, l2) = _evaluate_groups(groups, N_c)
    tri_dev = np.zeros(nf)
    tri_ang = np.zeros(nf)
    vid_all, nrm_all, tri_all = [], [], []
    for tris, X, nrm in res:
        for k in range(3):
            gi, gj = _global_index(k, l1, l2, N_c)
            vid = G_c[tris][:, gi, gj]                               # (T, m)
            d = np.linalg.norm(X[:, k] - P_c[vid], axis=-1)
            tri_dev[tris] = np.maximum(tri_dev[tris], d.max(axis=1))
            ok = ~skip[tris][:, gi, gj]
            ang = np.where(ok, _angle(nrm[:, k], Ncheck_nrm[vid]), 0.0)
            tri_ang[tris] = np.maximum(tri_ang[tris], ang.max(axis=1))
            vid_all.append(vid[ok])
            nrm_all.append(nrm[:, k][ok])
            tri_all.append(np.broadcast_to(tris[:, None], vid.shape)[ok])
    vid = np.concatenate(vid_all)
    nrm = np.concatenate(nrm_all)
    tri = np.concatenate(tri_all)
    _, first, inv = np.unique(vid, return_index=True, return_inverse=True)
    g1 = _angle(nrm, nrm[first][inv])
    tri_g1 = np.zeros(nf)
    np.maximum.at(tri_g1, tri, g1)
    np.maximum.at(tri_g1, tri[first][inv], g1)
    return tri_dev, tri_ang, tri_g1


class _Level:
    """One level of the fit: a triangle cage (the input, or a cropped refinement of the region
    around extraordinary vertices), its exact limit points and normals on the check grid ``Nc``
    (the fit grid ``N`` is every other one) and the per-triangle data of the fit. ``root``: the
    input triangle each face lies in."""

    def __init__(self, cage, fit_level, options, root):
        from . import subdivide
        self.cage, self.root = cage, root
        check_level = fit_level + 1
        fine = subdivide(cage, "loop", check_level, limit=True, **options)
        nf = cage.n_faces
        self.Gc = bary_table(nf, check_level, fine.face_indices)
        self.G = self.Gc[:, ::2, ::2]
        self.N, self.Nc = 1 << fit_level, 1 << check_level
        self.fit_level, self.check_level = fit_level, check_level
        self.P = np.asarray(fine.points, dtype=float)
        self.nrm = np.asarray(fine.normals, dtype=float)
        self.nb = _half_edges(cage)
        self.keep = ~np.asarray(cage.face_holes, dtype=bool)
        self.skip = _sharp_samples(cage, self.Gc, self.Nc)
        self.fi = cage.face_indices.reshape(-1, 3)
        self.alpha = corner_exponents(cage)
        self.A3 = self.alpha[self.fi]
        self.smooth_v = _smooth_vertices(cage).astype(float)
        self.graded = (np.asarray(cage.valence) != 6) & (self.smooth_v > 0)


def _rounds(d, cand, levels, overrides, tol, angular_tolerance, max_level):
    """Fit the triangles ``cand`` of level ``d``, raising the spans of those out of tolerance
    (neighbours within one level) up to ``max_level``:
    ``(groups, dev, ang, g1, levels, rounds)``."""
    levels = levels.copy()
    rounds = 0
    while True:
        rounds += 1
        groups = fit_triangles(d.P, d.G, levels, d.N, d.nb, d.A3, d.nrm, d.smooth_v, d.fi,
                               subset=cand, overrides=overrides)
        dev, ang, g1 = measure(d.cage, groups, d.P, d.Nc, d.Gc, d.nrm, d.nb, d.skip)
        dev[~cand], ang[~cand], g1[~cand] = 0, 0, 0
        bad = (dev > tol) | (np.maximum(ang, g1) > angular_tolerance)
        bad &= cand & (levels < max_level)
        if not bad.any():
            return groups, dev, ang, g1, levels, rounds
        raise_levels(levels, bad, cand, d.nb)


def raise_levels(levels, bad, cand, nb):
    """One more span level for the ``bad`` faces, in place, then the faces of ``cand`` raised
    until no neighbour (``nb``, -1 for none) is more than one level finer."""
    levels[bad] += 1
    while True:
        j = np.maximum(nb, 0)
        nl = np.where((nb >= 0) & cand[j], levels[j], 0).max(axis=1)
        low = cand & (levels < nl - 1)
        if not low.any():
            return
        levels[low] = nl[low] - 1


def graded_report(done, nf, size, patches_of, side_samples, levels0, fit_level, check_level,
                  tol, angular_tolerance, rounds, grade):
    """The patches and :class:`FitReport` of a graded fit (Loop here, quads in quad_fit) from its
    per-level results ``done`` = ``[(level, groups, fitted, dev, ang, g1)]``: the maxima over the
    fitted faces of every level, per base face too, and G1 across the levels (normals of the
    side samples that meet, ``side_samples(level, groups, fitted) -> (points, normals)``);
    ``patches_of(grade, level, groups, fitted)`` lists a level's patches."""
    from scipy.spatial import cKDTree
    patches = []
    max_dev = max_ang = max_g1 = 0.0
    tri_dev, tri_ang = np.zeros(nf), np.zeros(nf)
    grade_counts, pts, nrms = [], [], []
    for g, (dl, grp, fitted, dv, an, gg) in enumerate(done):
        max_dev = max(max_dev, float(dv[fitted].max(initial=0)))
        max_ang = max(max_ang, float(an[fitted].max(initial=0)))
        max_g1 = max(max_g1, float(gg[fitted].max(initial=0)))
        np.maximum.at(tri_dev, dl.root, np.where(fitted, dv, 0))
        np.maximum.at(tri_ang, dl.root, np.where(fitted, np.maximum(an, gg), 0))
        grade_counts.append(int(fitted.sum()))
        patches += patches_of(g, dl, grp, fitted)
        if len(done) > 1:
            a, b = side_samples(dl, grp, fitted)
            pts += a
            nrms += b
    cross = 0.0
    if len(done) > 1:
        X, Nn = np.concatenate(pts), np.concatenate(nrms)
        dist, idx = cKDTree(X).query(X, k=8, distance_upper_bound=1e-9 * size)
        for c in range(1, 8):
            ok = np.isfinite(dist[:, c])
            if ok.any():
                cross = max(cross, float(_angle(Nn[ok], Nn[idx[ok, c]]).max()))
        max_g1 = max(max_g1, cross)
    patches.sort(key=lambda q: (q.grade, q.triangle, q.corner))
    rep = FitReport(max_dev=max_dev, max_angle=max_ang, max_g1=max_g1, tri_dev=tri_dev,
                    tri_angle=tri_ang, levels=levels0, fit_level=fit_level,
                    check_level=check_level, tolerance=tol,
                    angular_tolerance=float(angular_tolerance), rounds=rounds,
                    extra={"level_counts": np.bincount(levels0[done[0][0].keep]).tolist(),
                           "grade_counts": grade_counts, "cross_level_g1": cross,
                           "graded_vertices": int(grade.sum())})
    return patches, rep


def _touching(fi, vmask):
    return vmask[fi].any(axis=1)


def refine_set(fi, nb, graded, cand, bad, ang, half):
    """Faces refined at the next level of the grading: the ``bad`` ones and every face at an
    extraordinary vertex (``graded``) of a refined face, closed so that no fitted face has a side
    ending at an extraordinary vertex of a refined one (its curve could not be cut there); a
    fitted face along a refined one must have its normals within ``half`` the angular tolerance
    of the limit (so that G1 across the levels is within it), else it is refined too.
    ``(active, graded vertices)``."""
    bad = bad.copy()
    while True:
        grade = np.zeros(len(graded), dtype=bool)
        grade[fi[bad].ravel()] = True
        grade &= graded
        active = bad.copy()
        while True:
            active |= cand & grade[fi].any(axis=1)
            more = np.zeros_like(grade)
            more[fi[active].ravel()] = True
            more &= graded & ~grade
            if not more.any():
                break
            grade |= more
        along = ((nb >= 0) & active[np.maximum(nb, 0)]).any(axis=1)
        border = cand & ~active & along & (ang > half)
        if not bad.any() or not border.any():
            return active, grade
        bad |= border


def _crop(cage, faces, rings, k=3):
    """The faces of ``cage`` (all ``k``-gons) within ``rings`` vertex rings of ``faces`` (mask), as
    a cage of their own (sharpness, knots and holes carried): ``(sub, face_map)`` (-1 for faces
    left out). Where the region would touch itself at a vertex only (non-manifold), every face
    around that vertex is kept too."""
    from .cage_ops import delete_faces
    fi = cage.face_indices.reshape(-1, k)
    v = np.zeros(cage.n_vertices, dtype=bool)
    v[fi[faces].ravel()] = True
    for _ in range(rings):
        near = v[fi].any(axis=1)
        v[fi[near].ravel()] = True
    inside = v[fi].all(axis=1) | faces
    for _ in range(20):
        if inside.all():
            return cage, np.arange(cage.n_faces)
        try:
            ed = delete_faces(cage, np.flatnonzero(~inside))
        except CageError as exc:
            got = getattr(exc, "indices", None)
            bad = np.asarray([] if got is None else got, dtype=np.int64).ravel()
            if "non-manifold" not in str(exc) or not len(bad):
                raise
            hit = np.zeros(cage.n_vertices, dtype=bool)
            hit[bad[(bad >= 0) & (bad < cage.n_vertices)]] = True
            inside |= hit[fi].any(axis=1)
            continue
        return ed.cage, ed.face_map
    raise CageError("B-rep grading: no manifold crop around the refined region")


def _split_half(n, c):
    """A half-edge curve (``n`` uniform spans, poles ``c`` (n + 3, 3)) cut at its middle: the
    ``(m, poles)`` of both halves, each on [0, 1] with ``m = max(1, n / 2)`` uniform spans, the
    second one reversed (from the far end back to the middle)."""
    from .bspline_patches import insertion_matrix
    kn = uniform_knots(n)
    add = [0.5] * (3 if n == 1 else 2)
    fine = np.sort(np.concatenate([kn, add]))
    T = insertion_matrix(kn, fine, DEGREE)
    q = T @ c
    m = max(1, n // 2)
    k = m + 3
    return (m, q[:k]), (m, q[k - 1:][::-1].copy())


def _cross_curves(d, groups, fitted, active):
    """The half-edge curves of fitted triangles of level ``d`` along edges they share with
    ``active`` ones, cut in two for the next level: rows ``(start, end, n, poles)`` with
    ``start``/``end`` the exact limit points at the ends of the child half-edge."""
    out = []
    N = d.N
    half = N // 2
    for r, _alphas, tris, poles in groups:
        n = 1 << r
        for t_i, tri in enumerate(tris.tolist()):
            if not fitted[tri]:
                continue
            for k in range(3):
                for which in (0, 1):
                    nbr = d.nb[tri, k if which == 0 else (k - 1) % 3]
                    if nbr < 0 or not active[nbr]:
                        continue
                    l = np.array([0, half // 2, half])
                    l1, l2 = (l, 0 * l) if which == 0 else (0 * l, l)
                    gi, gj = _global_index(k, l1, l2, N)
                    v0, vq, vm = d.G[tri, gi, gj]
                    c = poles[t_i, k, :, 0] if which == 0 else poles[t_i, k, 0, :]
                    (m, a), (_, b) = _split_half(n, c)
                    out.append((d.P[v0], d.P[vq], m, a))
                    out.append((d.P[vm], d.P[vq], m, b))
    return out


def _match_overrides(d, cand, rows, eps):
    """``{(triangle, k, which): (n, poles)}`` for the half-edges of ``cand`` triangles of level
    ``d`` whose exact end points are those of a row of :func:`_cross_curves`."""
    from scipy.spatial import cKDTree
    if not rows:
        return {}
    key = np.array([np.concatenate([a, b]) for a, b, _, _ in rows])
    tree = cKDTree(key)
    tris = np.flatnonzero(cand)
    half = d.N // 2
    out = {}
    for k in range(3):
        for which in (0, 1):
            l = np.array([0, half])
            l1, l2 = (l, 0 * l) if which == 0 else (0 * l, l)
            gi, gj = _global_index(k, l1, l2, d.N)
            q = np.concatenate([d.P[d.G[tris, gi[0], gj[0]]], d.P[d.G[tris, gi[1], gj[1]]]],
                               axis=1)
            dist, idx = tree.query(q, distance_upper_bound=eps)
            for t, ok, i in zip(tris.tolist(), np.isfinite(dist), idx.tolist()):
                if ok:
                    out[(t, k, which)] = rows[i][2:]
    return out


def _edge_samples(d, groups, fitted):
    """Exact limit points and fitted normals at the check samples on the sides of ``fitted``
    triangles (the sharp ones left out), for the G1 measure across levels."""
    res, (l1, l2) = _evaluate_groups(groups, d.Nc)
    side = (l1 == 0) | (l2 == 0) | (d.Nc - l1 - l2 == 0)
    pts, nrms = [], []
    for tris, _X, nrm in res:
        sel = fitted[tris]
        for k in range(3):
            gi, gj = _global_index(k, l1[side], l2[side], d.Nc)
            vid = d.Gc[tris[sel]][:, gi, gj]
            ok = ~d.skip[tris[sel]][:, gi, gj]
            pts.append(d.P[vid][ok])
            nrms.append(nrm[sel][:, k][:, side][ok])
    return pts, nrms


#: most levels of local refinement at an extraordinary vertex (the normal error halves per level
#: at valence 3, falls faster at the others)
MAX_GRADE = 9
#: largest limit-point refinement of one graded level (faces at its check level; the core's
#: own output-size guard may stop it earlier)
GRADE_BUDGET = 3e7


def _next_level(make, n_faces, fit_level, budget=None):
    """The next graded level (``make()``), or None where its check refinement would pass the
    budget or the core refuses it for its size (grading stops there; the report says what was
    achieved)."""
    budget = GRADE_BUDGET if budget is None else budget
    if n_faces * 4.0 ** (fit_level + 1) > budget:
        return None
    try:
        return make()
    except CageError as exc:
        if "output size" in str(exc) or "memory" in str(exc):
            return None
        raise


#: vertex rings kept around the refined region (its limit points must not see the crop's rim)
CROP_RINGS = 2


def fit_loop(cage, tolerance=None, angular_tolerance=0.5, max_level=3, min_level=0,
             options=None, max_grade=MAX_GRADE, grade_level=1):
    """:class:`FittedSet` of bicubic faces fitted to the Loop limit of triangle ``cage``.

    ``tolerance``: largest distance to the limit surface (absolute; default 1e-4 of the cage
    size); ``angular_tolerance`` in degrees, for the normals against the limit normals and between
    faces across smooth edges. Each triangle starts at one span per quad direction and is refined
    (spans doubled, its neighbours kept within one level) until both hold, up to ``2^max_level``
    spans.

    Graded corner regions: the limit's normal at a smooth extraordinary vertex varies like a
    power of the distance (``r^0.5`` at valence 3), which no polynomial face follows, so where
    the triangles around such a vertex stay out of tolerance they are refined by the Loop rules
    (a cropped copy of the region, up to ``max_grade`` times, spans up to ``2^grade_level``): the
    three children away from the vertex are fitted at the next level and the one at the vertex
    goes on, until it is within. A coarse face's edge curve along a refined neighbour is cut in
    two by knot insertion and given to the two children there, so the faces stay C0 (T-junctions
    that sewing cuts). The report says what was achieved (``report.within``), G1 measured across
    the levels too."""

    from . import subdivide
    if (np.asarray(cage.face_sizes) != 3).any():
        raise CageError("Loop B-rep: the cage must be all triangles")
    size = max(cage.bounding_size(), 1e-300)
    tol = 1e-4 * size if tolerance is None else float(tolerance)
    options = dict(options or {})
    fit_level = max(4, max_level + 3)          # N = 8 n samples per cage edge, 16 at least
    d = _Level(cage, fit_level, options, np.arange(cage.n_faces))
    nf = cage.n_faces
    cand = d.keep.copy()
    levels0 = np.full(nf, min_level, dtype=np.int64)
    groups, dev, ang, g1, levels0, rounds = _rounds(d, cand, levels0, {}, tol,
                                                    angular_tolerance, max_level)
    bad = cand & ((dev > tol) | (np.maximum(ang, g1) > angular_tolerance))
    active, grade = refine_set(d.fi, d.nb, d.graded, cand, bad & (max_grade > 0), ang,
                               angular_tolerance / 2)
    done = [(d, groups, cand & ~active, dev, ang, g1)]
    gfit = max(4, grade_level + 3)
    j = 0
    while active.any():
        j += 1
        rows = _cross_curves(d, groups, cand & ~active, active)
        sub, fmap = _crop(d.cage, active, CROP_RINGS)
        sroot = np.empty(sub.n_faces, dtype=np.int64)
        kept = fmap >= 0
        sroot[fmap[kept]] = d.root[kept]
        sact = np.zeros(sub.n_faces, dtype=bool)
        sact[fmap[active]] = True
        ref = subdivide(sub, "loop", 1, **options)
        snf = sub.n_faces
        croot = np.concatenate([np.repeat(sroot, 3), sroot])
        ccand = np.concatenate([np.repeat(sact, 3), sact])
        nxt, fmap2 = _crop(ref, ccand, CROP_RINGS)
        kept2 = fmap2 >= 0
        root2 = np.empty(nxt.n_faces, dtype=np.int64)
        root2[fmap2[kept2]] = croot[kept2]
        cand2 = np.zeros(nxt.n_faces, dtype=bool)
        cand2[fmap2[ccand]] = True
        del snf
        d2 = _next_level(lambda: _Level(nxt, gfit, options, root2), nxt.n_faces, gfit)
        if d2 is None:                 # over the budget: the last level's faces all kept
            done[-1] = (d, groups, cand, dev, ang, g1)
            break
        d, cand = d2, cand2 & d2.keep
        ov = _match_overrides(d, cand, rows, 1e-9 * size)
        lv = np.zeros(nxt.n_faces, dtype=np.int64)
        for (t, _k, _w), (m, _c) in ov.items():
            lv[t] = max(lv[t], int(np.log2(m)))
        groups, dev, ang, g1, lv, rr = _rounds(d, cand, lv, ov, tol, angular_tolerance,
                                               max(grade_level, int(lv.max(initial=0))))
        rounds += rr
        bad = cand & ((dev > tol) | (np.maximum(ang, g1) > angular_tolerance))
        active, _ = refine_set(d.fi, d.nb, d.graded, cand, bad & (j < max_grade), ang,
                               angular_tolerance / 2)
        done.append((d, groups, cand & ~active, dev, ang, g1))
    def patches_of(g, dl, grp, fitted):
        out = []
        for r, _alphas, tris, poles in grp:
            kn = uniform_knots(1 << r)
            for t_i, f in enumerate(tris.tolist()):
                if fitted[f]:
                    out += [FittedPatch(poles[t_i, k], kn, kn, triangle=int(dl.root[f]),
                                        corner=k, grade=g) for k in range(3)]
        return out

    patches, rep = graded_report(done, nf, size, patches_of, _edge_samples, levels0,
                                 fit_level, fit_level + 1, tol, angular_tolerance, rounds, grade)
    return FittedSet(patches, "loop", cage, rep)
