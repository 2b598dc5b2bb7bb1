"""Local subdivision matrices, their spectra and characteristic maps (thesis 2.3; SPEC §1-§7).

Curves (:func:`curve_local_matrix`): the uniform B-spline of degree l, built from its mask
``(1 + z)^(l+1) / 2^l``. The invariant neighbourhood is the ``l + 2`` points whose basis functions
reach the two spans next to the centre: a vertex for odd degree, a segment's middle for even
degree (thesis 2.3.1; 5 points for the cubic, and its matrix is the thesis' 5 x 5 one).

Surfaces (:func:`local_matrix`): **pulled out of the scheme's own level matrix**, so every rule of
the registered scheme is what is analysed. A disk of regular faces around one irregular element is
built (:func:`disk`), refined ``level + 1`` times with ``Subdivider.step``, and the rows and
columns of the invariant neighbourhood at levels ``level + 1`` and ``level`` are read from step
``level``'s matrix. The neighbourhood is found on each level's topology by walking the regular
grid from the centre, so no scheme's vertex numbering is assumed; the check that no row of the
neighbourhood reads a point outside it is made every time (the neighbourhood is invariant).

- ``primal`` (Catmull-Clark, cubic NURSS): a vertex of valence n among quads; the neighbourhood is
  its 2-ring, ``6n + 1`` points ``[V; (e_k, f_k) for each k; the 2-ring sector by sector]``, whose
  first ``2n + 1`` are the 1-ring (an invariant block of its own).
- ``dual`` (Doo-Sabin, quadratic NURSS): an n-gon among quads with valence-4 corners; the
  neighbourhood is the n corners and the 3n points around them (``4n``), corners first.
- ``triangle`` (Loop): a vertex of valence n among valence-6 triangles; its 2-ring, ``3n + 1``.

The C1 conditions of thesis 2.3 / Proposition 1 (:func:`check_spectrum`): lambda_0 = 1; for
surfaces lambda_1 = lambda_2 real and < 1 with every other eigenvalue smaller in modulus; for
curves lambda_1 real and < 1, the others smaller. :func:`report` writes the tables and PNG plots of
the spectra and of the characteristic maps (the neighbourhood with the two subdominant
eigenvectors as coordinates, refined by the scheme); ``python -m SubdivWorkbench analyse`` runs it.
"""

import json
import math
import os

import numpy as np
import scipy.sparse as sp

from .errors import CageError
from .files import atomic_path, write_atomic
from . import curves

KINDS = {"catmull-clark": "primal", "nurss-cubic": "primal", "doo-sabin": "dual",
         "nurss-quadratic": "dual", "loop": "triangle"}
#: spokes at a regular vertex of each kind (straight on = half of them round)
_REGULAR = {"primal": 4, "dual": 4, "triangle": 6}
TOL = 1e-9
#: imaginary parts below this are rounding (the eigenvalues are reported as real)
REAL_TOL = 1e-7


# ---- curves -----------------------------------------------------------------------------------
def curve_neighbourhood(degree):
    """Offsets of the invariant neighbourhood: ``-(m+1)..m+1`` around vertex 0 for odd degree
    ``2m+1``; ``-m..m+1`` around the segment (0, 1) for even degree ``2m``."""
    m = int(degree) // 2
    return np.arange(-(m + 1), m + 2) if degree % 2 else np.arange(-m, m + 2)


def curve_local_matrix(degree):
    """The ``(l+2) x (l+2)`` local subdivision matrix: ``S[r, j] = s_(r + shift - 2j)`` with the
    mask ``s`` of :func:`curves.mask` and the output numbering of :func:`curves.refine`."""
    degree = int(degree)
    if degree < 1:
        raise CageError(f"degree must be >= 1, got {degree}")
    s = curves.mask(degree)
    nb = curve_neighbourhood(degree)
    k = nb[:, None] + curves._shift(degree) - 2 * nb[None, :]
    return np.where((k >= 0) & (k <= degree + 1), s[np.clip(k, 0, degree + 1)], 0.0)


def curve_eigenvalues(degree):
    """Eigenvalues of :func:`curve_local_matrix`, by decreasing modulus (cubic: 1, 1/2, 1/4, 1/8,
    1/8)."""
    return spectrum(curve_local_matrix(degree))[0]


def curve_eigenvectors(degree):
    """``(values, vectors)`` of :func:`curve_local_matrix` (right eigenvectors in columns)."""
    return spectrum(curve_local_matrix(degree))


# ---- spectra ----------------------------------------------------------------------------------
def spectrum(S):
    """``(values, vectors)`` of a square matrix, by decreasing modulus (ties: larger real part
    first); real arrays when every eigenvalue is real."""
    S = np.asarray(S.toarray() if sp.issparse(S) else S, dtype=float)
    values, vectors = np.linalg.eig(S)
    order = np.lexsort((-values.imag, -values.real, -np.round(np.abs(values), 10)))
    values, vectors = values[order], vectors[:, order]
    # repeated (defective) eigenvalues come out of eig with imaginary parts near sqrt(eps)
    if np.all(np.abs(values.imag) <= REAL_TOL * max(1.0, float(np.abs(values).max()))):
        values, vectors = values.real.copy(), np.real_if_close(vectors, tol=1e6).real.copy()
    return values, vectors


def check_spectrum(values, surface=True, tol=1e-9):
    """The conditions of thesis 2.3: a dict of named booleans plus ``ok`` and the figures.

    surface: lambda_0 = 1, lambda_1 = lambda_2 real, lambda_1 < 1, |lambda_3| < lambda_1.
    curve: lambda_0 = 1, lambda_1 real and < 1, |lambda_2| < lambda_1.
    """
    lam = np.asarray(values)
    mod = np.abs(lam)
    sub = 2 if surface else 1                   # how many subdominant eigenvalues
    checks = {"lambda0 = 1": bool(abs(lam[0] - 1) <= tol),
              "only one eigenvalue of modulus 1": bool(len(lam) < 2 or mod[1] < 1 - tol)}
    l1 = lam[1]
    real = all(abs(np.imag(lam[i])) <= tol for i in range(1, sub + 1))
    checks["subdominant real"] = bool(real)
    if surface:
        checks["lambda1 = lambda2"] = bool(abs(lam[1] - lam[2]) <= tol)
    checks["0 < lambda1 < 1"] = bool(real and 0 < np.real(l1) < 1 - tol)
    rest = mod[sub + 1] if len(lam) > sub + 1 else 0.0
    checks[f"|lambda{sub + 1}| < lambda1"] = bool(rest < np.real(l1) - tol)
    return {"ok": all(checks.values()), "checks": checks, "lambda1": float(np.real(l1)),
            "next": float(rest), "gap": float(np.real(l1) - rest)}


# ---- the disks --------------------------------------------------------------------------------
def _coords(kind, n, rings):
    """Grid coordinates ``(sector, a, b)`` of the disk points in id order: the centre first
    (primal, triangle), then ring by ring, sector by sector (see :func:`disk`)."""
    ks, As, Bs = [], [], []
    if kind != "dual":
        ks, As, Bs = [np.zeros(1, np.int64)], [np.zeros(1, np.int64)], [np.zeros(1, np.int64)]
    first = 0 if kind == "dual" else 1
    last = rings - 1 if kind == "dual" else rings
    for r in range(first, last + 1):
        if kind == "triangle":                     # (r, 0), (r-1, 1) .. (1, r-1)
            a = np.arange(r, 0, -1)
            b = r - a
        else:                                      # (r, 0..r), then (r-1 .. first, r)
            a = np.concatenate([np.full(r + 1, r), np.arange(r - 1, first - 1, -1)])
            b = np.concatenate([np.arange(r + 1), np.full(r - first, r)])
        ks.append(np.repeat(np.arange(n), len(a)))
        As.append(np.tile(a, n))
        Bs.append(np.tile(b, n))
    return np.concatenate(ks), np.concatenate(As), np.concatenate(Bs)


def _region(kind, n, bound):
    """Grid coordinates of the part of the first ring of faces, ``bound`` edges across (the
    faces around the centre at a level ``log2(bound)`` levels down)."""
    k, a, b = np.meshgrid(np.arange(n), np.arange(bound + 1), np.arange(bound + 1),
                          indexing="ij")
    k, a, b = k.ravel(), a.ravel(), b.ravel()
    if kind == "dual":
        sel = (a < bound) & (b < bound)
    elif kind == "triangle":
        sel = (a >= 1) & (a + b <= bound)
    else:
        sel = a >= 1
    k, a, b = k[sel], a[sel], b[sel]
    if kind != "dual":                             # and the centre
        k, a, b = (np.concatenate([[0], x]) for x in (k, a, b))
    return k, a, b


def disk(kind, n, rings):
    """``(points (m, 3), faces, (sector, a, b))``: a disk around one irregular element.

    primal: vertex 0 of valence n; sector k holds the points ``a u_k + b u_k+1`` (a >= 1, b >= 0,
    max(a, b) <= rings) and the quads between them; ``(0, b)`` is sector k+1's ``(b, 0)``.
    dual: the n-gon of corners ``Q_k(0, 0)``; sector k holds ``(a + 1/2) u_k + (b + 1/2) u_k+1``
    (0 <= a, b < rings), its quads, and the quads of the strip to sector k+1.
    triangle: vertex 0 of valence n; sector k holds ``a u_k + b u_k+1`` (a >= 1, a + b <= rings)
    and the triangles between them. ``u_k = (cos 2 pi k/n, sin 2 pi k/n)``; faces counter-clockwise.
    """
    if kind not in _REGULAR:
        raise CageError(f"unknown neighbourhood kind {kind!r}; use one of {sorted(_REGULAR)}")
    n, rings = int(n), int(rings)
    if n < 3:
        raise CageError(f"valence must be >= 3, got {n}")
    k, a, b = _coords(kind, n, rings)
    ang = 2 * np.pi * np.arange(n + 1) / n
    u = np.stack([np.cos(ang), np.sin(ang), np.zeros(n + 1)], axis=1)
    off = 0.5 if kind == "dual" else 0.0
    pts = (a + off)[:, None] * u[k] + (b + off)[:, None] * u[k + 1]
    if kind != "dual":
        pts[0] = 0.0
    ident = lambda kk, aa, bb: _point_id(kind, n, kk, aa, bb)          # noqa: E731
    faces = []
    sec = np.arange(n)
    if kind == "primal":
        for i in range(rings):
            for j in range(rings):
                quad = [ident(sec, i, j), ident(sec, i + 1, j), ident(sec, i + 1, j + 1),
                        ident(sec, i, j + 1)]
                faces.append(np.stack(quad, axis=1))
    elif kind == "triangle":
        for i in range(rings):
            for j in range(rings - i):
                faces.append(np.stack([ident(sec, i, j), ident(sec, i + 1, j),
                                       ident(sec, i, j + 1)], axis=1))
                if i + j <= rings - 2:
                    faces.append(np.stack([ident(sec, i + 1, j), ident(sec, i + 1, j + 1),
                                           ident(sec, i, j + 1)], axis=1))
    else:
        nxt = (sec + 1) % n
        for i in range(rings - 1):
            for j in range(rings - 1):
                faces.append(np.stack([ident(sec, i, j), ident(sec, i + 1, j),
                                       ident(sec, i + 1, j + 1), ident(sec, i, j + 1)], axis=1))
            faces.append(np.stack([ident(sec, 0, i), ident(sec, 0, i + 1), ident(nxt, i + 1, 0),
                                   ident(nxt, i, 0)], axis=1))
    out = [list(f) for block in faces for f in block.tolist()]
    if kind == "dual":
        out.insert(0, ident(sec, 0, 0).tolist())
    return pts, out, (k, a, b)


def _point_id(kind, n, k, a, b):
    """Point id of grid coordinates (arrays) in the order of :func:`_coords`."""
    k, a, b = (np.broadcast_to(np.asarray(x, dtype=np.int64), np.broadcast(k, a, b).shape)
               for x in (k, a, b))
    if kind == "dual":
        r = np.maximum(a, b)
        pos = np.where(a == r, b, 2 * r - a)
        return n * r * r + k * (2 * r + 1) + pos
    # points on spoke k+1 (a = 0) belong to sector k+1
    on = (a == 0) & (b > 0)
    k, a, b = np.where(on, (k + 1) % n, k), np.where(on, b, a), np.where(on, 0, b)
    if kind == "triangle":
        r = a + b
        ids = 1 + n * r * (r - 1) // 2 + k * r + b
    else:
        r = np.maximum(a, b)
        pos = np.where(a == r, b, 2 * r - a)
        ids = 1 + n * r * (r - 1) + k * 2 * r + pos
    return np.where((a == 0) & (b == 0), 0, ids)


def neighbourhood_size(kind, n):
    return {"primal": 6 * n + 1, "dual": 4 * n, "triangle": 3 * n + 1}[kind]


# ---- walking a regular grid on a topology ----------------------------------------------------
def _rot(t, h, steps):
    """Spoke ``steps`` places counter-clockwise (negative: clockwise) from half-edge ``h``."""
    h = np.array(h, copy=True)
    for _ in range(abs(steps)):
        h = (t.he_rot if steps > 0 else t.he_rot_cw)[h]
    return h


def _walk(t, start, a, b, regular, dual):
    """Ends of walks on a regular grid: from half-edge ``start`` (which arrives at the first
    point: a spoke of the centre for primal / triangle grids, arriving at (1, 0); the twin of the
    central face's half-edge out of corner k for dual grids, arriving at the corner (0, 0)) go
    straight on to ``(a, 0)``, turn left towards the sector's second spoke direction and go
    ``b`` steps straight on. Straight on at a regular vertex is the spoke opposite the arriving
    edge (half the valence round); the turn is ``half - 1`` spokes clockwise from it."""
    half = regular // 2
    h = np.array(start, copy=True)
    if not dual:                                   # the spoke itself is the first step
        a = a - 1
    for s in range(int(max(a.max(initial=0), 0))):
        go = a > s
        h[go] = _rot(t, t.he_twin[h[go]], half)
    turn = b > 0
    h[turn] = _rot(t, t.he_twin[h[turn]], -(half - 1))
    for s in range(1, int(max(b.max(initial=0), 1))):
        go = b > s
        h[go] = _rot(t, t.he_twin[h[go]], half)
    if (h < 0).any():
        raise CageError("the neighbourhood walk left the regular part of the disk")
    return t.he_tip[h]


def _centre_starts(t, pos, kind, n):
    """Half-edges the walks start from, found from the refined positions: the centre's spokes
    (primal, triangle) or the central face's corners (dual), rotated to match sector 0."""
    ang0 = 0.0 if kind != "dual" else np.pi / n
    if kind != "dual":
        cand = np.flatnonzero(t.valence == n) if n != _REGULAR[kind] else np.arange(t.n_vertices)
        v = int(cand[np.argmin(np.linalg.norm(pos[cand, :2], axis=1))])
        hs = np.flatnonzero(t.face_indices == v)
        tips = pos[t.he_tip[hs], :2]
    else:
        sizes = t.face_sizes
        cand = np.flatnonzero(sizes == n)
        centroid = np.add.reduceat(pos[t.face_indices, :2], t.face_offsets[:-1])
        centroid = centroid / sizes[:, None]
        f = int(cand[np.argmin(np.linalg.norm(centroid[cand], axis=1))])
        hs = np.arange(t.face_offsets[f], t.face_offsets[f + 1])
        tips = pos[t.face_indices[hs], :2]
    diff = np.angle(np.exp(1j * (np.arctan2(tips[:, 1], tips[:, 0]) - ang0)))
    h0 = hs[np.argmin(np.abs(diff))]
    if kind != "dual":
        starts = [h0]
        for _ in range(n - 1):
            starts.append(int(t.he_rot[starts[-1]]))
        return np.array(starts)
    base = t.face_offsets[t.he_face[h0]]
    size = t.face_offsets[t.he_face[h0] + 1] - base
    return t.he_twin[base + (h0 - base + np.arange(n)) % size]


def grid_ids(t, pos, kind, n, k, a, b):
    """Ids of the grid points ``(sector k, a, b)`` (arrays) on topology ``t`` with positions
    ``pos``, found by walking from the centre (the centre itself included for primal and
    triangle kinds when asked for ``(k, 0, 0)``)."""
    starts = _centre_starts(t, pos, kind, n)
    if kind == "dual":
        return _walk(t, starts[k], a, b, _REGULAR[kind], True)
    ids = np.empty(len(k), dtype=np.int64)
    centre = (a == 0) & (b == 0)
    ids[centre] = t.face_indices[starts[0]]
    on = (a == 0) & ~centre                        # spoke k+1 belongs to sector k+1
    kk = np.where(on, (k + 1) % n, k)
    aa, bb = np.where(on, b, a), np.where(on, 0, b)
    rest = ~centre
    ids[rest] = _walk(t, starts[kk[rest]], aa[rest], bb[rest], _REGULAR[kind], False)
    return ids


def neighbourhood(t, pos, kind, n):
    """Ids of the invariant neighbourhood on topology ``t`` (positions ``pos``), in the order of
    :func:`disk`'s first two rings."""
    return grid_ids(t, pos, kind, n, *_coords(kind, n, 2))


# ---- local matrices of surface schemes ----------------------------------------------------------
def _subdivider(scheme):
    from .schemes import make_subdivider
    sub = make_subdivider(scheme)
    kind = KINDS.get(sub.name)
    if kind is None:
        raise CageError(f"no neighbourhood is known for scheme {sub.name!r}; "
                        f"analysable: {', '.join(sorted(KINDS))}")
    return sub, kind


def _disk_cage(kind, n, rings, intervals):
    from .cage import Cage
    pts, faces, _ = disk(kind, n, rings)
    knots = None
    if intervals is not None:
        d = np.asarray(intervals, dtype=float).ravel()
        if len(d) != n:
            raise CageError(f"expected {n} intervals (one per spoke / central edge), got {len(d)}")
        k = np.arange(n)
        if kind == "dual":
            c = _point_id(kind, n, k, 0, 0)
            pairs = np.stack([c, np.roll(c, -1)], axis=1)
        else:
            pairs = np.stack([np.zeros(n, dtype=np.int64), _point_id(kind, n, k, 1, 0)], axis=1)
        knots = {}
        for (i, j), v in zip(pairs.tolist(), d.tolist()):
            knots[(i, j)] = v
            knots[(j, i)] = v
    return Cage(pts, faces, knots=knots)


def local_matrix(scheme, valence, *, intervals=None, level=0, rings=3):
    """The local subdivision matrix (dense) of ``scheme`` around an irregular element of
    ``valence`` (a vertex; for dual schemes an n-gon), at refinement ``level`` (stationary
    schemes: every level gives the same matrix).

    intervals : n knot intervals for the NURSS schemes: on the spokes of the vertex (primal), on
        the edges of the central face (dual); other edges keep the default 1.
    Returns ``S`` (``m x m``) in the order of :func:`neighbourhood`.
    """
    sub, kind = _subdivider(scheme)
    n = int(valence)
    cage = _disk_cage(kind, n, max(int(rings), 3), intervals)
    sub.check(cage)
    pos = cage.points
    current = cage
    ids_before = None
    for lev in range(int(level) + 1):
        step, child = sub.step(current)
        child_pos = step.apply(pos)
        if lev == int(level):
            ids_before = neighbourhood(current.topology, pos, kind, n)
            ids_after = neighbourhood(child.topology, child_pos, kind, n)
            M = step.matrix().tocsr()
        current = child.with_points(child_pos)
        pos = child_pos
    rows = M[ids_after]
    inside = np.zeros(rows.shape[1], dtype=bool)
    inside[ids_before] = True
    coo_rows = rows.tocoo()
    leak = np.abs(coo_rows.data[~inside[coo_rows.col]])
    if len(leak) and leak.max() > 1e-12:
        raise CageError(f"{sub.name}: the neighbourhood is not invariant (weight "
                        f"{leak.max():.3g} outside it)")
    return rows[:, ids_before].toarray()


def eigenvalues(scheme, valence, **kw):
    """All eigenvalues of :func:`local_matrix`, by decreasing modulus."""
    return spectrum(local_matrix(scheme, valence, **kw))[0]


def eigenvectors(scheme, valence, **kw):
    """``(values, vectors)`` of :func:`local_matrix` (right eigenvectors in columns)."""
    return spectrum(local_matrix(scheme, valence, **kw))


def closed_form_subdominant(scheme, n):
    """Published subdominant eigenvalues: Catmull-Clark (SPEC §2), Doo-Sabin 1/2 (the n-gon's
    circulant ``alpha``: 1, 1/2, 1/2, 1/4, ...), Loop ``3/8 + cos(2 pi/n)/4``; the NURSS schemes
    with equal intervals are their uniform schemes. None otherwise."""
    c = math.cos(2 * math.pi / n)
    scheme = {"nurss-cubic": "catmull-clark", "nurss-quadratic": "doo-sabin"}.get(scheme, scheme)
    if scheme == "catmull-clark":
        return 5 / 16 + (c + math.cos(math.pi / n) * math.sqrt(2 * (9 + c))) / 16
    if scheme == "doo-sabin":
        return 0.5
    if scheme == "loop":
        return 3 / 8 + c / 4
    return None


def subdominant_basis(S, values=None):
    """A real ``(m, 2)`` basis of the subdominant eigenspace (lambda_1 = lambda_2 real: its null
    space; a complex pair: real and imaginary parts)."""
    values, vectors = spectrum(S) if values is None else (values, None)
    lam = values[1]
    if np.iscomplexobj(values) and abs(np.imag(lam)) > TOL:
        v = spectrum(S)[1][:, 1]
        return np.stack([v.real, v.imag], axis=1)
    _, s, vt = np.linalg.svd(np.asarray(S) - np.real(lam) * np.eye(len(S)))
    return vt[-2:].T


# ---- characteristic map --------------------------------------------------------------------
def characteristic_map(scheme, valence, levels=4, **kw):
    """The characteristic map's control net: the neighbourhood (as a cage of its own) with the
    subdominant eigenvectors as (x, y), refined ``levels`` times by the scheme.

    Returns a dict: ``points`` (N, 2), ``faces`` (list of index lists) of the refined faces over
    the ring of patches around the centre, ``signed_areas`` of those faces and ``folds`` (faces
    whose orientation differs from the majority: 0 for a regular-looking map). For a scheme that
    is not stationary (NURSS with uneven ``intervals``) the eigenvectors are those of ``level``
    and the net is refined with the cage's intervals: an illustration, not the exact map.
    """
    sub, kind = _subdivider(scheme)
    n = int(valence)
    S = local_matrix(scheme, n, **kw)
    basis = subdominant_basis(S)
    _, faces, (k, a, b) = disk(kind, n, 2)
    # rotate and scale the eigenspace basis so that sector k's first point lies near angle k
    ring = np.flatnonzero((np.maximum(a, b) == (0 if kind == "dual" else 1)) & (b == 0))
    target = np.stack([np.cos(2 * np.pi * k[ring] / n), np.sin(2 * np.pi * k[ring] / n)], 1)
    A, *_ = np.linalg.lstsq(basis[ring], target, rcond=None)
    xy = basis @ A
    cage = _disk_cage(kind, n, 2, kw.get("intervals")).with_points(
        np.column_stack([xy, np.zeros(len(xy))]))
    out = sub.refine(cage, int(levels))
    t = out.topology
    inside = np.zeros(t.n_vertices, dtype=bool)
    inside[grid_ids(t, out.points, kind, n, *_region(kind, n, 2 ** int(levels)))] = True
    fo, fi = t.face_offsets, t.face_indices
    keep = np.flatnonzero(np.minimum.reduceat(inside[fi], fo[:-1]))
    p2 = out.points[:, :2]
    faces_out = [fi[fo[f]:fo[f + 1]].tolist() for f in keep]
    x, y = p2[fi, 0], p2[fi, 1]
    nxt = t.he_next
    area = 0.5 * np.add.reduceat(x * y[nxt] - x[nxt] * y, fo[:-1])[keep]
    sign = np.sign(np.median(area)) or 1.0
    return {"points": p2, "faces": faces_out, "signed_areas": area,
            "folds": int(np.count_nonzero(np.sign(area) != sign)), "eigenvalues": spectrum(S)[0]}


# ---- reports ------------------------------------------------------------------------------
def scheme_table(scheme, valences=range(3, 13), progress=None, **kw):
    """Rows (dicts) of the spectrum and checks per valence (``progress(done, total)`` after each
    valence; it may raise to stop)."""
    rows = []
    valences = list(valences)
    for done, n in enumerate(valences):
        if progress is not None:
            progress(done, len(valences))
        values = eigenvalues(scheme, n, **kw)
        chk = check_spectrum(values, surface=True)
        closed = closed_form_subdominant(scheme, n) if not kw.get("intervals") else None
        rows.append({"valence": int(n), "size": len(values),
                     "eigenvalues": [_number(v) for v in values],
                     "lambda1": chk["lambda1"], "lambda2": _number(values[2]),
                     "lambda3": float(abs(values[3])), "closed_form": closed,
                     "error": None if closed is None else abs(chk["lambda1"] - closed),
                     "checks": chk["checks"], "ok": chk["ok"]})
    return rows


def curve_table(degrees=range(1, 7)):
    rows = []
    for degree in degrees:
        values = curve_eigenvalues(degree)
        chk = check_spectrum(values, surface=False)
        rows.append({"degree": int(degree), "size": len(values),
                     "eigenvalues": [_number(v) for v in values], "lambda1": chk["lambda1"],
                     "checks": chk["checks"], "ok": chk["ok"]})
    return rows


def _number(v):
    v = complex(v)
    return v.real if abs(v.imag) <= TOL else [v.real, v.imag]


def _fmt(v):
    return f"{v:.6f}" if not isinstance(v, list) else f"{v[0]:.6f}{v[1]:+.6f}i"


def format_scheme_table(scheme, rows):
    lines = [f"{scheme}: local subdivision matrix of the invariant neighbourhood",
             f"{'n':>3} {'size':>4} {'lambda1':>10} {'lambda2':>10} {'|lambda3|':>10} "
             f"{'closed form':>12} {'|error|':>9}  C1 check"]
    for r in rows:
        cf = "-" if r["closed_form"] is None else f"{r['closed_form']:.6f}"
        err = "-" if r["error"] is None else f"{r['error']:.1e}"
        failed = [k for k, v in r["checks"].items() if not v]
        lines.append(f"{r['valence']:>3} {r['size']:>4} {r['lambda1']:>10.6f} "
                     f"{_fmt(r['lambda2']):>10} {r['lambda3']:>10.6f} {cf:>12} {err:>9}  "
                     f"{'ok' if r['ok'] else 'FAILS: ' + ', '.join(failed)}")
    return "\n".join(lines)


def format_curve_table(rows):
    lines = ["uniform B-spline curves: local subdivision matrix (thesis 2.3)",
             f"{'degree':>6} {'size':>4}  eigenvalues  (check)"]
    for r in rows:
        vals = ", ".join(_fmt(v) for v in r["eigenvalues"])
        failed = [k for k, v in r["checks"].items() if not v]
        lines.append(f"{r['degree']:>6} {r['size']:>4}  {vals}  "
                     f"({'ok' if r['ok'] else 'FAILS: ' + ', '.join(failed)})")
    return "\n".join(lines)


def report(scheme, out_dir, valences=range(3, 13), plots=True, map_levels=4, progress=None,
           **kw):
    """Spectra and checks of ``scheme`` for ``valences``; writes ``<scheme>-spectrum.png``,
    ``<scheme>-characteristic-maps.png``, ``<scheme>.json`` and ``<scheme>.txt`` into
    ``out_dir``. Returns ``{"rows": ..., "files": [...], "text": ...}``. ``progress(done,
    total)`` is called between steps and may raise (e.g. ``Cancelled``) to stop before any file
    is written."""
    os.makedirs(out_dir, exist_ok=True)
    valences = list(valences)
    total = len(valences) * (2 if plots else 1) + 1
    step = (lambda done, _n: progress(done, total)) if progress is not None else None
    rows = scheme_table(scheme, valences, progress=step, **kw)
    text = format_scheme_table(scheme, rows)
    files = []
    maps = {}
    if plots:
        for k, n in enumerate(valences):
            if progress is not None:
                progress(len(valences) + k, total)
            maps[n] = characteristic_map(scheme, n, levels=map_levels, **kw)
        if progress is not None:
            progress(total - 1, total)
        for r in rows:
            r["map_folds"] = maps[r["valence"]]["folds"]
        files += _plot_scheme(scheme, rows, maps, out_dir)
        text += "\ncharacteristic maps: " + ", ".join(
            f"n={n}: {'no folds' if m['folds'] == 0 else str(m['folds']) + ' folded faces'}"
            for n, m in maps.items())
    base = os.path.join(out_dir, scheme)
    write_atomic(base + ".json", json.dumps({"scheme": scheme, "rows": rows}, indent=1))
    write_atomic(base + ".txt", text + "\n")
    files += [base + ".json", base + ".txt"]
    return {"rows": rows, "files": files, "text": text}


def curve_report(out_dir, degrees=range(1, 7), plots=True):
    os.makedirs(out_dir, exist_ok=True)
    rows = curve_table(degrees)
    text = format_curve_table(rows)
    files = []
    if plots:
        files.append(_plot_curves(rows, out_dir))
    path = os.path.join(out_dir, "curves.txt")
    write_atomic(path, text + "\n")
    write_atomic(os.path.join(out_dir, "curves.json"), json.dumps({"rows": rows}, indent=1))
    return {"rows": rows, "files": files + [path, os.path.join(out_dir, "curves.json")],
            "text": text}


def _savefig(fig, path):
    """``fig`` as a PNG at ``path``, written atomically."""
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _plot_scheme(scheme, rows, maps, out_dir):
    plt = _pyplot()
    from matplotlib.collections import PolyCollection
    files = []
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 5))
    ns = [r["valence"] for r in rows]
    top = min(6, min(r["size"] for r in rows))
    mods = np.array([[abs(complex(*v) if isinstance(v, list) else v) for v in
                      r["eigenvalues"][:top]] for r in rows])
    for i in range(top):
        ax1.plot(ns, mods[:, i], "o-", ms=4, label=f"|lambda{i}|")
    cf = [r["closed_form"] for r in rows]
    if all(c is not None for c in cf):
        ax1.plot(ns, cf, "kx", ms=9, label="closed form lambda1")
    ax1.set_xlabel("valence n")
    ax1.set_ylabel("modulus")
    ax1.set_title(f"{scheme}: largest eigenvalues")
    ax1.legend(fontsize=8)
    ax1.grid(alpha=0.3)
    for r in rows:
        z = np.array([complex(*v) if isinstance(v, list) else complex(v)
                      for v in r["eigenvalues"]])
        real = np.abs(z.imag) <= TOL
        x = np.full(len(z), r["valence"])
        ax2.scatter(x[real], np.abs(z[real]), s=14, c="tab:blue", alpha=0.6)
        ax2.scatter(x[~real], np.abs(z[~real]), s=20, c="tab:red", marker="x")
    ax2.set_yscale("log")
    ax2.set_xlabel("valence n")
    ax2.set_ylabel("|eigenvalue|")
    ax2.set_title("whole spectrum (x: complex)")
    ax2.grid(alpha=0.3, which="both")
    fig.tight_layout()
    path = os.path.join(out_dir, f"{scheme}-spectrum.png")
    _savefig(fig, path)
    plt.close(fig)
    files.append(path)
    cols = min(5, len(maps))
    rows_n = int(math.ceil(len(maps) / cols))
    fig, axes = plt.subplots(rows_n, cols, figsize=(3 * cols, 3 * rows_n), squeeze=False)
    for ax in axes.ravel():
        ax.set_axis_off()
    for ax, (n, m) in zip(axes.ravel(), maps.items()):
        polys = [m["points"][f] for f in m["faces"]]
        bad = np.sign(m["signed_areas"]) != np.sign(np.median(m["signed_areas"]))
        ax.add_collection(PolyCollection(polys, facecolors=np.where(bad, "tab:red", "none"),
                                         edgecolors="tab:blue", linewidths=0.3))
        ax.autoscale_view()
        ax.set_aspect("equal")
        ax.set_title(f"n = {n}" + ("" if not m["folds"] else f" ({m['folds']} folds)"),
                     fontsize=9)
    fig.suptitle(f"{scheme}: characteristic maps (control nets)")
    fig.tight_layout()
    path = os.path.join(out_dir, f"{scheme}-characteristic-maps.png")
    _savefig(fig, path)
    plt.close(fig)
    files.append(path)
    return files


def _plot_curves(rows, out_dir):
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 4))
    for r in rows:
        vals = [abs(complex(*v) if isinstance(v, list) else v) for v in r["eigenvalues"]]
        ax.semilogy(range(len(vals)), vals, "o-", label=f"degree {r['degree']}")
    ax.set_xlabel("index")
    ax.set_ylabel("|eigenvalue|")
    ax.set_title("uniform B-spline curves: local subdivision matrix")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    path = os.path.join(out_dir, "curves-spectrum.png")
    _savefig(fig, path)
    plt.close(fig)
    return path


# ---- command line (SubdivWorkbench.cli loads these) ---------------------------------------
cli_help = "eigen-analysis of the local subdivision matrices (thesis 2.3), with plots"


#: what the command line accepts: the local matrices are dense (size ~ valence * rings^2)
MAX_VALENCE = 64
MAX_DEGREE = 12
MAX_ITEMS = 64
MAX_LEVEL = 8


def _range(text, lowest, highest, what):
    import argparse
    try:
        if "-" in text:
            lo, hi = text.split("-", 1)
            lo, hi = int(lo), int(hi)
            if hi < lo:
                raise ValueError
            if lo < lowest or hi > highest:
                raise argparse.ArgumentTypeError(f"{what} must be in {lowest}..{highest}: {text!r}")
            out = list(range(lo, hi + 1))
        else:
            out = [int(v) for v in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a range like 3-12 or a list like 3,5,6: "
                                         f"{text!r}") from None
    if not out or min(out) < lowest or max(out) > highest:
        raise argparse.ArgumentTypeError(f"{what} must be in {lowest}..{highest}: {text!r}")
    if len(out) > MAX_ITEMS:
        raise argparse.ArgumentTypeError(f"at most {MAX_ITEMS} {what}, got {len(out)}")
    return out


def _valences(text):
    return _range(text, 3, MAX_VALENCE, "valences")


def _degrees(text):
    return _range(text, 1, MAX_DEGREE, "degrees")


def _level(text):
    import argparse
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if not 0 <= value <= MAX_LEVEL:
        raise argparse.ArgumentTypeError(f"level must be in 0..{MAX_LEVEL}, got {value}")
    return value


def _intervals(text):
    import argparse
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a list of numbers: {text!r}") from None
    if len(values) > MAX_VALENCE or not all(math.isfinite(v) and v >= 0 for v in values):
        raise argparse.ArgumentTypeError(f"intervals must be at most {MAX_VALENCE} finite "
                                         f"numbers >= 0: {text!r}")
    return values


def cli_add_arguments(parser):
    parser.add_argument("--scheme", action="append", choices=sorted(KINDS),
                        help="surface scheme (repeatable; default: every registered one)")
    parser.add_argument("--valences", type=_valences, default=list(range(3, 13)),
                        help="valences, as 3-12 or 3,5,8 (default 3-12)")
    parser.add_argument("--curves", type=_degrees, default=None, metavar="DEGREES",
                        help="also the uniform B-spline curves of these degrees (e.g. 1-6)")
    parser.add_argument("--intervals", type=_intervals,
                        help="NURSS: n knot intervals on the spokes (primal) or the central "
                             "face's edges (dual), for a single valence n")
    parser.add_argument("--level", type=_level, default=0,
                        help="refinement level of the local matrix (non-stationary schemes)")
    parser.add_argument("--out", default="analysis", help="folder for the report files")
    parser.add_argument("--no-plots", action="store_true", help="tables only")
    parser.add_argument("--json", action="store_true", help="print JSON instead of tables")


def cli_run(args):
    from .schemes import available_schemes
    schemes = args.scheme or [s for s in available_schemes() if s in KINDS]
    missing = [s for s in schemes if s not in available_schemes()]
    if missing:
        raise CageError(f"schemes not available in this build: {', '.join(missing)}")
    if min(args.valences) < 3:
        raise CageError("valences must be >= 3")
    kw = {"level": int(args.level)}
    if args.intervals is not None:
        if len(args.valences) != 1 or len(args.intervals) != args.valences[0]:
            raise CageError("--intervals needs a single valence n and n values")
        kw["intervals"] = args.intervals
    results = {}
    for scheme in schemes:
        results[scheme] = report(scheme, args.out, args.valences, plots=not args.no_plots, **kw)
    if args.curves:
        results["curves"] = curve_report(args.out, args.curves, plots=not args.no_plots)
    if args.json:
        print(json.dumps({k: {"rows": v["rows"], "files": v["files"]}
                          for k, v in results.items()}, indent=1))
    else:
        for v in results.values():
            print(v["text"])
            print("wrote " + ", ".join(v["files"]))
            print()
    return 0


__all__ = ["curve_local_matrix", "curve_eigenvalues", "curve_eigenvectors", "curve_neighbourhood",
           "spectrum", "check_spectrum", "disk", "neighbourhood", "local_matrix", "eigenvalues",
           "eigenvectors", "closed_form_subdominant", "subdominant_basis", "characteristic_map",
           "scheme_table", "curve_table", "report", "curve_report"]
