"""Subdivision curves (thesis ch. 2; SPEC §1): refinement, limit points and tangents, exact limits.

Schemes, chosen by ``degree`` l >= 1 and ``intervals``:

- uniform B-spline of degree l: mask = coefficients of ``(1 + z)^(l+1) / 2^l`` (thesis 2.2.1);
  l = 2 is Chaikin (``3/4 P_i + 1/4 P_i+1``, ``1/4 P_i + 3/4 P_i+1``), l = 3 the cubic
  (edge ``(P_i + P_i+1)/2``, vertex ``(P_i-1 + 6 P_i + P_i+1)/8``);
- non-uniform quadratic, ``intervals[i]`` per control point (SPEC §1 ``Q_2i``, ``Q_2i+1``);
- non-uniform cubic, ``intervals[i]`` on the segment ``P_i P_i+1`` (SPEC §1 ``E_i``, ``V_i``).
  Zero intervals are multiple knots (cubic: one zero a double knot, C1; two adjacent zeros a triple
  knot, C0); a 0/0 in a rule falls back to the uniform weights (thesis 4.1.2), which is exact there.

**Parametrisation** (kept by every function here). Uniform curves have all intervals 1. Parameter 0
is the *site* of P_0 for odd degree (the knot where P_0's limit point lies) and, for even degree,
the knot between the central spans of P_0 and P_1. Consecutive odd-degree sites are one segment
interval apart; the central span of an even-degree point is its interval. Refinement keeps the
parametrisation: the refined points with the refined intervals are the same curve at the same
parameters. In B-spline terms (the convention of OCCT's periodic curves): point i is the
coefficient of the basis function supported on ``[k_(i-l), k_(i+1)]``, and the knot span
``[k_j, k_j+1]`` has length ``d_(j + l//2)``.

**Open curves** are extended past each end by a point reflection through the end *site*, which is
P_0 itself for odd degree and the knot between P_0 and P_1 for even degree (where even masks are
centred): ``P_-k = 2 P_0 - P_k`` (odd), ``P_-k = P_0 + P_1 - P_k+1`` (even, uniform), intervals
mirrored likewise. The rules are symmetric, so the extension is the same at every level and the
scheme is stationary. What this means:

- odd degree: the curve starts at P_0 (the refined P_0 is P_0) with tangent along ``P_1 - P_0``,
  and all even derivatives vanish there (a natural end; zero curvature for the cubic). For the
  uniform cubic this is the Catmull-Clark rule of a crease ending at a corner: ``V' = V`` and the
  edge midpoint. ``n`` points refine to ``2n - 1``. The limit is the uniform (non-uniform cubic:
  the knot-interval) B-spline of the extended polygon, from the site of P_0 to that of P_n-1
  (one span per segment);
- even degree: the curve runs from the knot between P_0 and P_1 (for Chaikin the midpoint of the
  first segment, tangent to it) to the one between P_n-2 and P_n-1; ``n`` points refine to
  ``2n - 2``. For Chaikin and the non-uniform quadratic no phantom point is ever read: this is plain
  Chaikin with no end rule, and its limit is the quadratic B-spline of the given points over the
  spans whose basis functions are all present. To start at P_0 instead, repeat the end points
  (:func:`pinned`): the curve then begins with a straight piece along the first segment.

``limit_bspline`` returns that limit exactly: clamped knots for open curves (end multiplicity
``l + 1``, so ``poles[0]`` is the start point), periodic knots for closed ones.
"""

import numpy as np
import scipy.sparse as sp

from .errors import CageError


class CurveError(CageError):
    """A polygon, degree or knot intervals that do not define the requested curve."""


# ---- checks ---------------------------------------------------------------------------------
def _points(points):
    p = np.array(points, dtype=float, copy=True)
    if p.ndim == 1:
        p = p[:, None]
    if p.ndim != 2 or p.shape[1] < 1:
        raise CurveError(f"points must be an (n, d) array, got shape {np.shape(points)}")
    bad = np.flatnonzero(~np.isfinite(p).all(axis=1))
    if len(bad):
        raise CurveError(f"NaN or infinite coordinates at points {bad[:8].tolist()}", bad.tolist())
    return p


def _check(n, degree, closed, intervals):
    """Validated ``(degree, intervals or None)`` for ``n`` points."""
    if isinstance(degree, bool) or int(degree) != degree or int(degree) < 1:
        raise CurveError(f"degree must be an integer >= 1, got {degree!r}")
    degree = int(degree)
    least = 3 if closed else (3 if degree % 2 == 0 else 2)
    if n < least:
        kind = "closed" if closed else f"open degree-{degree}"
        raise CurveError(f"a {kind} curve needs at least {least} points, got {n}")
    if intervals is None:
        return degree, None
    if degree not in (2, 3):
        raise CurveError(f"knot intervals are for degree 2 (per point) or 3 (per segment), "
                         f"not degree {degree}")
    d = np.array(intervals, dtype=float).ravel()
    want = n if (closed or degree == 2) else n - 1
    if len(d) != want:
        what = "point" if degree == 2 else "segment"
        raise CurveError(f"degree {degree} {'closed' if closed else 'open'}: expected {want} "
                         f"intervals (one per {what}), got {len(d)}")
    bad = np.flatnonzero(~np.isfinite(d) | (d < 0))
    if len(bad):
        raise CurveError(f"knot intervals must be finite and >= 0; bad at {bad[:8].tolist()}",
                         bad.tolist())
    if not (d > 0).any():
        raise CurveError("all knot intervals are zero")
    return degree, d


# ---- uniform masks ----------------------------------------------------------------------------
def mask(degree):
    """The refinement mask ``s_k``, k = 0..l+1: coefficients of ``(1 + z)^(l+1) / 2^l``."""
    c = np.array([1.0])
    for _ in range(int(degree) + 1):
        c = np.convolve(c, [1.0, 1.0])
    return c / 2.0 ** int(degree)


def _shift(degree):
    """Output index o is the mask's natural index ``o + shift``: vertex points at even o for odd
    degree, the pair of segment i at 2i, 2i+1 for even degree."""
    return degree // 2 + 1


def _n_out(n, degree, closed):
    return 2 * n if closed else (2 * n - 1 if degree % 2 else 2 * n - 2)


# ---- extension past the ends -------------------------------------------------------------------
def _extension(j, n, degree, closed):
    """Extended point indices ``j`` (any integers) as affine combinations of the n points:
    ``(entry, column, weight)`` triplets (see the module docstring)."""
    j = np.asarray(j, dtype=np.int64)
    q = np.arange(len(j))
    if closed:
        return q, j % n, np.ones(len(j))
    zeros = np.zeros(len(j), dtype=np.int64)
    if degree % 2:                                   # reflections through P_0 and P_n-1
        p = 2 * (n - 1)
        k, r = np.divmod(j, p)
        real = r <= n - 1                            # else P_j = 2 P_n-1 - P_(p-r)
        cols = [np.where(real, r, p - r), zeros + (n - 1), zeros + (n - 1), zeros]
        vals = [np.where(real, 1.0, -1.0), np.where(real, 0.0, 2.0), 2.0 * k, -2.0 * k]
        return np.tile(q, 4), np.concatenate(cols), np.concatenate(vals)
    p = 2 * (n - 2)                                  # reflections through the end segments' middles
    k, r = np.divmod(j, p)
    real = r <= n - 1                                # else P_j = P_n-2 + P_n-1 - P_(2n-3-r)
    refl = np.where(real, 0.0, 1.0)
    cols = [np.where(real, r, 2 * n - 3 - r), zeros + (n - 2), zeros + (n - 1), zeros, zeros + 1]
    vals = [np.where(real, 1.0, -1.0), refl + k, refl + k, -1.0 * k, -1.0 * k]
    return np.tile(q, 5), np.concatenate(cols), np.concatenate(vals)


def _extension_matrix(lo, hi, n, degree, closed):
    """Sparse ``(hi - lo) x n``: the extended points ``lo..hi-1``."""
    r, c, v = _extension(np.arange(lo, hi), n, degree, closed)
    m = sp.csr_matrix((v, (r, c)), shape=(hi - lo, n))
    m.eliminate_zeros()
    return m


def _interval_at(d, i, n, degree, closed):
    """Knot intervals at extended indices ``i`` (per segment for odd degree, per point for even)."""
    i = np.asarray(i, dtype=np.int64)
    if d is None:
        return np.ones(len(i))
    if closed:
        return d[i % n]
    if degree % 2:
        p = 2 * (n - 1)
        r = i % p
        return d[np.where(r <= n - 2, r, p - 1 - r)]
    # even open: only the outermost spans lie past the ends, and no refinement reads them
    inside = (i >= 0) & (i < n)
    return np.where(inside, d[np.clip(i, 0, n - 1)], 1.0)


# ---- one level ------------------------------------------------------------------------------
def _uniform_entries(n_out, degree):
    """``(rows, extended point index, weight)`` of ``out[o] = sum_k s_k P_((o + shift - k)/2)``."""
    s = mask(degree)
    o, k = np.meshgrid(np.arange(n_out), np.arange(degree + 2), indexing="ij")
    sel = (o + _shift(degree) - k) % 2 == 0
    return o[sel], (o + _shift(degree) - k)[sel] // 2, s[k[sel]]


def _cubic_entries(n, closed, di):
    """Non-uniform cubic (SPEC §1): ``out[2i] = V_i``, ``out[2i+1] = E_i``."""
    i = np.arange(-1, n)                                   # E_-1 .. E_n-1
    dm, d0, dp = di(i - 1), di(i), di(i + 1)
    den = 2.0 * (dm + d0 + dp)
    ok = den > 0
    wa = np.where(ok, (d0 + 2.0 * dp) / np.where(ok, den, 1.0), 0.5)   # E_i on P_i
    wb = np.where(ok, (2.0 * dm + d0) / np.where(ok, den, 1.0), 0.5)   # E_i on P_i+1
    v = np.arange(n)
    a_, b_ = di(v - 1), di(v)
    s = a_ + b_
    ok = s > 0
    alpha = np.where(ok, b_ / (2.0 * np.where(ok, s, 1.0)), 0.25)      # weight of E_i-1
    beta = np.where(ok, a_ / (2.0 * np.where(ok, s, 1.0)), 0.25)       # weight of E_i
    wa_prev, wb_prev, wa_v, wb_v = wa[v], wb[v], wa[v + 1], wb[v + 1]
    rows = [2 * v, 2 * v, 2 * v]
    cols = [v - 1, v, v + 1]
    vals = [alpha * wa_prev, 0.5 + alpha * wb_prev + beta * wa_v, beta * wb_v]
    e = np.arange(n if closed else n - 1)
    rows += [2 * e + 1, 2 * e + 1]
    cols += [e, e + 1]
    vals += [wa[e + 1], wb[e + 1]]
    return np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)


def _quadratic_entries(n, closed, di):
    """Non-uniform quadratic (SPEC §1): ``Q_2i``, ``Q_2i+1`` on segment i."""
    e = np.arange(n if closed else n - 1)
    a_, b_ = di(e), di(e + 1)
    den = 2.0 * (a_ + b_)
    ok = den > 0
    den = np.where(ok, den, 1.0)
    q0 = np.where(ok, (a_ + 2.0 * b_) / den, 0.75)
    q1 = np.where(ok, b_ / den, 0.25)
    rows = [2 * e, 2 * e, 2 * e + 1, 2 * e + 1]
    cols = [e, e + 1, e, e + 1]
    vals = [q0, 1.0 - q0, q1, 1.0 - q1]
    return np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)


def _refined_intervals(d, n, degree, closed):
    """Intervals after one level: every interval becomes two halves (SPEC §1)."""
    if d is None:
        return None
    half = 0.5 * d
    if degree == 3:
        return np.repeat(half, 2)                          # segments (V_i E_i), (E_i V_i+1)
    # quadratic, per new point: Q_2i gets d_i / 2, Q_2i+1 gets d_i+1 / 2
    e = np.arange(n if closed else n - 1)
    out = np.empty(2 * len(e))
    out[0::2] = half[e]
    out[1::2] = half[(e + 1) % n]
    return out


def refinement_matrix(n, degree=3, closed=False, intervals=None):
    """One level as a sparse matrix: ``(R, new_intervals)``, ``R`` of shape ``(n_out, n)``
    (rows sum to 1), ``new_intervals`` None for uniform curves."""
    degree, d = _check(int(n), degree, closed, intervals)
    n_out = _n_out(n, degree, closed)
    di = lambda i: _interval_at(d, i, n, degree, closed)        # noqa: E731
    if d is None:
        rows, cols, vals = _uniform_entries(n_out, degree)
    elif degree == 3:
        rows, cols, vals = _cubic_entries(n, closed, di)
    else:
        rows, cols, vals = _quadratic_entries(n, closed, di)
    lo, hi = int(cols.min()), int(cols.max()) + 1
    A = sp.csr_matrix((vals, (rows, cols - lo)), shape=(n_out, hi - lo))
    R = (A @ _extension_matrix(lo, hi, n, degree, closed)).tocsr()
    if not closed and degree % 2:                              # the ends are P_0, P_n-1 exactly
        keep = np.ones(n_out)
        keep[[0, n_out - 1]] = 0.0
        ends = sp.csr_matrix(([1.0, 1.0], ([0, n_out - 1], [0, n - 1])), shape=(n_out, n))
        R = (sp.diags(keep) @ R + ends).tocsr()
    R.eliminate_zeros()
    return R, _refined_intervals(d, n, degree, closed)


def stencils(n, degree=3, levels=1, closed=False, intervals=None):
    """``(S, intervals)``: all ``levels`` composed, ``S`` of shape ``(n_out, n)``."""
    levels = _levels(levels)
    S = sp.identity(int(n), format="csr")
    d = intervals
    for _ in range(levels):
        R, d = refinement_matrix(S.shape[0], degree, closed, d)
        S = (R @ S).tocsr()
    if levels == 0:
        _check(int(n), degree, closed, intervals)
    return S, (None if d is None else np.asarray(d, dtype=float))


def _levels(levels):
    from .schemes.base import check_levels
    try:
        return check_levels(levels)              # whole numbers 0..64 only (None, "abc", 2.9: no)
    except CageError as exc:
        raise CurveError(f"levels must be an integer >= 0 (at most 64), got {levels!r}: "
                         f"{exc}") from None


def refine(points, degree=3, levels=1, closed=False, intervals=None):
    """Refine a polygon ``levels`` times.

    points : (n, d) float. degree : 1, 2 (Chaikin), 3, ... intervals : None (uniform), or per
    point (degree 2) / per segment (degree 3; open: n - 1 values, closed: n).
    Returns ``(points, intervals)``: the refined polygon and its intervals (None when uniform).
    """
    p = _points(points)
    levels = _levels(levels)
    degree, d = _check(len(p), degree, closed, intervals)
    for _ in range(levels):
        R, d = refinement_matrix(len(p), degree, closed, d)
        p = R @ p
    return p, (None if d is None else d.copy())


def pinned(points, degree, intervals=None):
    """An open polygon whose even-degree limit starts at its first point and ends at its last:
    the end points repeated (the extra ones take the interval of the end point; the curve then
    begins with a straight piece along the first segment). Odd degrees already end there and are
    returned unchanged. Returns ``(points, intervals)``."""
    p = _points(points)
    if int(degree) % 2:
        return p, (None if intervals is None else np.asarray(intervals, dtype=float))
    p = np.concatenate([p[:1], p, p[-1:]])
    if intervals is None:
        return p, None
    d = np.asarray(intervals, dtype=float).ravel()
    return p, np.concatenate([d[:1], d, d[-1:]])


# ---- the limit as a B-spline ----------------------------------------------------------------
def _knots(j, n, degree, closed, d):
    """Knot values ``k_j`` of the global numbering (see the module docstring)."""
    j = np.asarray(j, dtype=np.int64)
    m = degree // 2
    base = 0 if degree % 2 else 1                 # k_j = sum of intervals base .. j+m-1
    q = j + m
    top, bottom = int(max(q.max(), base)), int(min(q.min(), base))
    # summed outwards from the knot at parameter 0, so a knot's value does not depend on the range
    up = np.concatenate([[0.0], np.cumsum(_interval_at(d, np.arange(base, top), n, degree,
                                                       closed))])
    down = np.concatenate([[0.0], np.cumsum(_interval_at(d, np.arange(base - 1, bottom - 1, -1),
                                                         n, degree, closed))])
    return np.where(q >= base, up[np.clip(q - base, 0, None)],
                    -down[np.clip(base - q, 0, None)])


def _insert(degree, t, c, u, times):
    """Knot insertion (Boehm; The NURBS Book A5.1) of ``u`` ``times`` times into ``(t, c)``."""
    if times <= 0:
        return t, c
    p = degree
    k = int(np.searchsorted(t, u, side="right")) - 1
    s = int(np.count_nonzero(t == u))
    Q = np.empty((len(c) + times,) + c.shape[1:])
    Q[:k - p + 1] = c[:k - p + 1]
    Q[k - s + times:] = c[k - s:]
    R = c[k - p:k - s + 1].copy()
    L = k - p
    for j in range(1, times + 1):
        L = k - p + j
        i = np.arange(p - j - s + 1)
        alpha = ((u - t[L + i]) / (t[i + k + 1] - t[L + i]))[:, None]
        R[i] = alpha * R[i + 1] + (1.0 - alpha) * R[i]
        Q[L] = R[0]
        Q[k + times - j - s] = R[p - j - s]
    Q[L + 1:k - s] = R[1:k - s - L]
    return np.insert(t, k + 1, np.full(times, u)), Q


def _clamp(degree, t, c, a, b):
    """Clamped ``(knots, poles)`` of the spline ``(t, c)`` restricted to ``[a, b]`` (knots of t
    with multiplicity <= degree)."""
    t, c = _insert(degree, t, c, a, degree - int(np.count_nonzero(t == a)))
    t, c = _insert(degree, t, c, b, degree - int(np.count_nonzero(t == b)))
    ia = int(np.flatnonzero(t == a)[-1])
    jb = int(np.flatnonzero(t == b)[0])
    knots = np.concatenate([np.full(degree + 1, a), t[ia + 1:jb], np.full(degree + 1, b)])
    return knots, c[ia - degree:jb]


def _groups(t):
    """``(first index, multiplicity)`` of each run of equal knots."""
    t = np.asarray(t)
    first = np.flatnonzero(np.concatenate([[True], t[1:] != t[:-1]]))
    return first, np.diff(np.concatenate([first, [len(t)]]))


def _merge(degree, knots, poles, tol):
    """Interior knots of multiplicity > degree (left by zero intervals, and by refining them:
    halves of zero are zero) lowered to ``degree`` where the curve is continuous; the poles of
    the zero-length basis functions there are dropped. Raises where the curve breaks."""
    first, mult = _groups(knots)
    inner = (first > 0) & (first + mult < len(knots)) & (mult > degree)
    g, mu = first[inner], mult[inner]
    if not len(g):
        return knots, poles
    left, right = g - 1, g + mu - degree - 1          # the last pole before, first pole after
    gap = np.linalg.norm(poles[left] - poles[right], axis=1)
    bad = gap > tol
    if bad.any():
        _breaks(knots[g[bad]].tolist())
    count = mu - degree                   # knots g .. g+count-1 go, and the poles g .. right
    idx = np.repeat(g, count) + np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count)
    keep_k = np.ones(len(knots), dtype=bool)
    keep_p = np.ones(len(poles), dtype=bool)
    keep_k[idx] = False
    keep_p[idx] = False
    return knots[keep_k], poles[keep_p]


def _unclamped(p, degree, closed, d):
    """``(t, c, a, b)``: a B-spline with unclamped ends whose valid range ``[a, b]`` is the curve
    (open: the extended polygon; closed: one period, starting at the knot of highest
    multiplicity, so a break point, if any, is at the seam)."""
    n = len(p)
    m = degree // 2
    if not closed:
        ph = m if degree % 2 else m - 1            # phantom points past each end
        lo, hi = -ph, n + ph
        c = _extension_matrix(lo, hi, n, degree, False) @ p
        t = _knots(np.arange(lo - degree, hi + 1), n, degree, False, d)
        return t, c, float(t[degree]), float(t[len(c)])
    r = _seam(n, degree, d)
    t = _knots(np.arange(r - degree, r + n + degree + 1), n, degree, True, d)
    c = np.roll(p, -r, axis=0)
    return t, np.concatenate([c, c[:degree]]), float(t[degree]), float(t[degree + n])


def _seam(n, degree, d):
    """Index r of the point that starts the period of a closed curve: its knot ``k_r`` begins a
    group of equal knots (OCCT needs that), the group of highest multiplicity."""
    spans = _interval_at(d, np.arange(n) + degree // 2, n, degree, True)     # [k_j, k_j+1]
    if (spans > 0).all():
        return 0
    nz = np.flatnonzero(spans > 0)
    nz = np.concatenate([nz, nz + n])
    j = np.arange(n)
    run = nz[np.searchsorted(nz, j)] - j           # zero spans from j on: multiplicity - 1
    start = np.roll(spans, 1) > 0
    return int(np.flatnonzero(start)[np.argmax(run[start])])


def limit_bspline(points, degree, closed=False, intervals=None):
    """The exact limit curve as B-spline data ``(degree, knots, poles)``.

    Open curves: clamped knots, ``len(knots) == len(poles) + degree + 1``, from 0 to the end
    parameter (:func:`parameter_range`); ``poles[0]``, ``poles[-1]`` are the end points.
    Closed curves: periodic, ``len(knots) == len(poles) + 1`` (one period; pole i is the
    coefficient of the basis function on ``[k_(i-l), k_(i+1)]``, indices periodic), the period
    starting at a knot that begins a group (so the poles may be a rotation of the points); a
    closed curve with a knot of multiplicity above the degree comes back clamped instead, opened
    at that knot. Interior knots have multiplicity <= degree;
    :func:`part_arguments` gives the arguments of ``Part.BSplineCurve.buildFromPolesMultsKnots``.
    """
    p = _points(points)
    degree, d = _check(len(p), degree, closed, intervals)
    t, c, a, b = _unclamped(p, degree, closed, d)
    if not b > a:
        raise CurveError("the curve has zero parameter length (its intervals are all zero)")
    if closed:
        _, mult = _groups(t[degree:len(t) - degree])
        if mult.max() <= degree:
            return degree, t[degree:degree + len(p) + 1].copy(), c[:len(p)].copy()
    knots, poles = _clamp(degree, t, c, a, b)
    tol = 1e-9 * max(float(np.linalg.norm(np.ptp(p, axis=0))), 1.0)
    if closed and np.linalg.norm(poles[0] - poles[-1]) > tol:
        _breaks([a])
    knots, poles = _merge(degree, knots, poles, tol)
    return degree, knots, poles


def _breaks(params):
    raise CurveError(f"the limit curve breaks at parameters {list(params)[:6]}: too many "
                     f"adjacent zero knot intervals (a cubic takes at most two, a quadratic one); "
                     f"make one of them nonzero or split the curve")


def is_periodic(degree, knots, poles):
    """Whether :func:`limit_bspline` data is periodic (else clamped)."""
    return len(knots) == len(poles) + 1


def part_arguments(degree, knots, poles):
    """``(poles, mults, knots, periodic, degree)`` for OCCT's ``buildFromPolesMultsKnots``
    (distinct knots with multiplicities), from :func:`limit_bspline` data; poles as an (m, 3)
    array (2-D points get z = 0). For a periodic curve whose first knot has multiplicity m the
    poles are rotated by m - 1 places: OCCT counts the flat knots from the first knot's last
    copy (measured with FreeCAD 0.20.2)."""
    knots = np.asarray(knots, dtype=float)
    poles = np.asarray(poles, dtype=float)
    periodic = is_periodic(degree, knots, poles)
    if poles.shape[1] < 3:
        poles = np.hstack([poles, np.zeros((len(poles), 3 - poles.shape[1]))])
    first, mults = _groups(knots)
    if periodic:
        mults[-1] = mults[0]
        # OCCT counts a periodic curve's flat knots from the last copy of its first knot
        poles = np.roll(poles, 1 - int(mults[0]), axis=0)
    return poles, mults.astype(int), knots[first], periodic, int(degree)


def _scipy_spline(p, degree, closed, d):
    """A ``scipy.interpolate.BSpline`` of the limit curve and the parameter range of its data."""
    from scipy.interpolate import BSpline
    deg, knots, poles = limit_bspline(p, degree, closed, d)
    if not is_periodic(deg, knots, poles):
        return BSpline(knots, poles, deg), knots[0], knots[-1]
    n = len(poles)         # one period more each side (written so that equal knots stay equal)
    t = np.concatenate([knots[0] - (knots[n] - knots[n - deg:n]), knots,
                        knots[n] + (knots[1:deg + 1] - knots[0])])
    return (BSpline(t, np.concatenate([poles, poles[:deg]]), deg, extrapolate="periodic"),
            knots[0], knots[-1])


def sites(n, degree=3, closed=False, intervals=None):
    """Parameter of each point's limit point (see :func:`limit_points`)."""
    degree, d = _check(int(n), degree, closed, intervals)
    i = np.arange(n)
    m = degree // 2
    if degree % 2:
        s = _knots(i - m, n, degree, closed, d)                       # the knot at point i
    else:
        s = _knots(i - m, n, degree, closed, d) + 0.5 * _interval_at(d, i, n, degree, closed)
    if not closed and degree % 2 == 0:                               # ends: the curve's ends
        s[0], s[-1] = 0.0, float(_knots([n - 1 - m], n, degree, False, d)[0])
    return s


def evaluate(points, params, degree=3, closed=False, intervals=None, derivative=0):
    """The limit curve (or its ``derivative``-th derivative in the parameter) at ``params``."""
    p = _points(points)
    degree, d = _check(len(p), degree, closed, intervals)
    spline, a, b = _scipy_spline(p, degree, closed, d)
    x = np.asarray(params, dtype=float)
    if closed:                                   # a closed curve opened at a break knot
        x = a + np.mod(x - a, b - a)
    return spline(x, nu=int(derivative)) if derivative else spline(x)


def limit_points(points, degree=3, closed=False, intervals=None):
    """Limit point of every point: the curve at the point's site (odd degree: the knot of the
    point; even degree: the middle of its central span). For open even-degree curves the first and
    last points have no site on the curve; their entries are the curve's end points. For the
    uniform cubic this is ``(P_i-1 + 4 P_i + P_i+1)/6``; SPEC §1 gives the non-uniform cubic."""
    p = _points(points)
    return evaluate(p, sites(len(p), degree, closed, intervals), degree, closed, intervals)


def limit_tangents(points, degree=3, closed=False, intervals=None):
    """Derivative ``dC/dt`` at the sites of :func:`limit_points` (right derivative at a C0
    knot). Uniform cubic: ``(P_i+1 - P_i-1) / 2``; non-uniform cubic: ``3 (L+ - L-) / (d_i-1 +
    d_i)`` (SPEC §1). The thesis' eigenvector ``a_1 = P_i+1 - P_i-1`` is twice this."""
    p = _points(points)
    return evaluate(p, sites(len(p), degree, closed, intervals), degree, closed, intervals,
                    derivative=1)


def parameter_range(n, degree=3, closed=False, intervals=None):
    """``(start, end)`` of the curve's parameter (closed: one period)."""
    degree, d = _check(int(n), degree, closed, intervals)
    m = degree // 2
    if closed:
        return 0.0, float(_knots([n - m if degree % 2 else n + 1 - m], n, degree, True, d)[0])
    end = n - 1 - m
    return 0.0, float(_knots([end], n, degree, False, d)[0])


__all__ = ["CurveError", "mask", "refine", "refinement_matrix", "stencils", "pinned",
           "limit_bspline", "part_arguments", "sites", "evaluate", "limit_points",
           "limit_tangents", "parameter_range"]
