"""Independent references for the core tests: B-spline evaluation written here or by scipy.

Nothing in this file imports SubdivWorkbench.
"""

import numpy as np
from scipy.interpolate import BSpline


def grid_cage_arrays(m, n, rng=None, bump=0.3, jitter=0.1):
    """An m x n grid of points (i, j, z) with random heights; quads counter-clockwise seen from +z.

    Returns ``(points (m*n, 3), faces (f, 4), index(i, j))``.
    """
    rng = np.random.default_rng(1) if rng is None else rng
    i, j = np.meshgrid(np.arange(m, dtype=float), np.arange(n, dtype=float), indexing="ij")
    pts = np.stack([i + jitter * rng.standard_normal(i.shape),
                    j + jitter * rng.standard_normal(i.shape),
                    bump * rng.standard_normal(i.shape)], axis=-1).reshape(-1, 3)

    def index(a, b):
        return a * n + b

    faces = [(index(a, b), index(a + 1, b), index(a + 1, b + 1), index(a, b + 1))
             for a in range(m - 1) for b in range(n - 1)]
    return pts, np.array(faces), index


def uniform_knots(count, degree):
    """Uniform knots ``0, 1, ..., count + degree`` for ``count`` control points."""
    return np.arange(count + degree + 1, dtype=float)


def tensor_eval(net, degree, u, v, spacing=1.0, offset=0.0):
    """Evaluate the uniform tensor-product B-spline with control net ``net`` (m, n, 3) and knot
    spacing ``spacing`` (knot k at ``offset + k * spacing``) at parameters ``(u, v)``."""
    m, n = net.shape[:2]
    tu = offset + spacing * uniform_knots(m, degree)
    tv = offset + spacing * uniform_knots(n, degree)
    Bu = BSpline.design_matrix(u, tu, degree).toarray()
    Bv = BSpline.design_matrix(v, tv, degree).toarray()
    return np.einsum("pi,pj,ijc->pc", Bu, Bv, net)


def cubic_basis(t):
    """Uniform cubic B-spline blending weights of P_{i-1}, P_i, P_{i+1}, P_{i+2} at t in [0, 1)."""
    t = np.asarray(t, dtype=float)
    return np.stack([(1 - t) ** 3, 3 * t ** 3 - 6 * t ** 2 + 4, -3 * t ** 3 + 3 * t ** 2 + 3 * t + 1,
                     t ** 3], axis=-1) / 6.0


def periodic_cubic(poly, u):
    """Closed uniform cubic B-spline of polygon ``poly`` (N, 3); vertex i sits at u = i."""
    poly = np.asarray(poly)
    N = len(poly)
    i = np.floor(u).astype(int)
    w = cubic_basis(u - i)
    idx = (i[:, None] + np.arange(-1, 3)[None]) % N
    return np.einsum("pk,pkc->pc", w, poly[idx])


def quadratic_centered(x):
    """Centred uniform quadratic B-spline basis (support [-1.5, 1.5])."""
    x = np.abs(np.asarray(x, dtype=float))
    return np.where(x < 0.5, 0.75 - x ** 2, np.where(x < 1.5, 0.5 * (1.5 - x) ** 2, 0.0))


def periodic_quadratic(poly, u, spacing=1.0, first=0.0):
    """Closed uniform quadratic B-spline: control point r centred at ``first + r * spacing``."""
    poly = np.asarray(poly)
    N = len(poly)
    period = N * spacing
    out = np.zeros((len(u), poly.shape[1]))
    for r in range(N):
        c = first + r * spacing
        d = (u - c + period / 2) % period - period / 2
        out += quadratic_centered(d / spacing)[:, None] * poly[r]
    return out


def boundary_loop(faces_offsets, faces_indices, start):
    """The boundary loop of a polygon mesh as a vertex sequence starting at ``start`` (walks the
    directed boundary edges: those whose reverse is not in any face)."""
    fo, fi = faces_offsets, faces_indices
    directed = {}
    for f in range(len(fo) - 1):
        loop = fi[fo[f]:fo[f + 1]]
        for k in range(len(loop)):
            directed[(int(loop[k]), int(loop[(k + 1) % len(loop)]))] = True
    nxt = {a: b for (a, b) in directed if (b, a) not in directed}
    seq = [start]
    while nxt[seq[-1]] != start:
        seq.append(nxt[seq[-1]])
    return seq
