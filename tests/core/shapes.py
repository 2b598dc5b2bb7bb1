"""Small cages built in the tests (independent of examples/ and of the package)."""

import numpy as np

# unit cube, vertex index 4x + 2y + z, faces counter-clockwise seen from outside
CUBE_POINTS = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
CUBE_FACES = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]


def torus(nu=4, nv=4, R=3.0, r=1.0):
    """A torus of nu x nv quads (the thesis' 16-vertex ring for 4 x 4)."""
    u = np.arange(nu) * 2 * np.pi / nu
    v = np.arange(nv) * 2 * np.pi / nv
    U, V = np.meshgrid(u, v, indexing="ij")
    P = np.stack([(R + r * np.cos(V)) * np.cos(U), (R + r * np.cos(V)) * np.sin(U),
                  r * np.sin(V)], -1).reshape(-1, 3)

    def idx(i, j):
        return (i % nu) * nv + (j % nv)

    F = [(idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1))
         for i in range(nu) for j in range(nv)]
    return P, F


def mixed_cage():
    """A closed cage with a triangle-capped prism and pentagon: n-gons and valences 3..5.

    A pentagonal prism (two pentagons, five quads) with one quad split into two triangles."""
    ang = 2 * np.pi * np.arange(5) / 5
    bottom = np.stack([np.cos(ang), np.sin(ang), np.zeros(5)], 1)
    top = bottom + [0, 0, 1.5]
    pts = np.vstack([bottom, top])
    faces = [tuple(range(4, -1, -1)), tuple(range(5, 10))]
    for i in range(5):
        j = (i + 1) % 5
        if i == 0:
            faces += [(i, j, j + 5), (i, j + 5, i + 5)]
        else:
            faces.append((i, j, j + 5, i + 5))
    return pts, faces


def open_grid(m=6, n=5, seed=0):
    """An open m x n vertex grid (quads, ccw from +z) with random heights."""
    rng = np.random.default_rng(seed)
    i, j = np.meshgrid(np.arange(m, dtype=float), np.arange(n, dtype=float), indexing="ij")
    pts = np.stack([i, j, 0.3 * rng.standard_normal(i.shape)], -1).reshape(-1, 3)
    faces = [(a * n + b, (a + 1) * n + b, (a + 1) * n + b + 1, a * n + b + 1)
             for a in range(m - 1) for b in range(n - 1)]
    return pts, faces


def tri_grid(m, n, height=None):
    """An open m x n vertex grid of triangles (two per square, counter-clockwise from +z);
    ``height(i, j)`` gives z (flat without it)."""
    i, j = np.meshgrid(np.arange(m, dtype=float), np.arange(n, dtype=float), indexing="ij")
    z = np.zeros_like(i) if height is None else height(i, j)
    pts = np.stack([i, j, z], -1).reshape(-1, 3)
    v = (np.arange(m - 1)[:, None] * n + np.arange(n - 1)[None, :]).ravel()
    faces = np.stack([np.stack([v, v + n, v + n + 1], 1), np.stack([v, v + n + 1, v + 1], 1)],
                     1).reshape(-1, 3)
    return pts, [tuple(int(x) for x in f) for f in faces]
