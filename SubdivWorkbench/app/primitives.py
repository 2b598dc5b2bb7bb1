"""Cage primitives: ``(points (n, 3) float, faces list of tuples)``, counter-clockwise from outside.

Pure numpy (no FreeCAD), so tests and the core can use them too.
"""

import numpy as np

KINDS = ("cube", "cylinder", "torus", "plane")


def cube(size=10.0, divisions=1):
    """An axis-aligned cube from the origin to ``size``, each side split into ``divisions``^2 quads."""
    d = int(divisions)
    if d < 1:
        raise ValueError(f"cube divisions must be >= 1, got {d}")
    size = _positive(size, "cube size")
    g = np.linspace(0.0, size, d + 1)
    points, index = [], {}

    def vid(p):
        key = tuple(int(round(c / size * d)) for c in p)
        if key not in index:
            index[key] = len(points)
            points.append(tuple(k * size / d for k in key))
        return index[key]

    faces = []
    # each side: a fixed axis and value, two running axes (u, v) ordered so u x v points outward
    for axis, value, sign in [(a, v, s) for a in range(3) for v, s in ((0.0, -1), (size, 1))]:
        u_axis, v_axis = [(1, 2), (2, 0), (0, 1)][axis]
        if sign < 0:
            u_axis, v_axis = v_axis, u_axis
        for i in range(d):
            for j in range(d):
                quad = []
                for di, dj in ((0, 0), (1, 0), (1, 1), (0, 1)):
                    p = [0.0, 0.0, 0.0]
                    p[axis] = value
                    p[u_axis] = g[i + di]
                    p[v_axis] = g[j + dj]
                    quad.append(vid(p))
                faces.append(tuple(quad))
    return np.array(points, dtype=float), faces


def cylinder(radius=5.0, height=10.0, sides=8, segments=1, caps=True):
    """A cylinder around z from 0 to ``height``: ``sides`` around, ``segments`` along, n-gon caps."""
    n, m = int(sides), int(segments)
    if n < 3 or m < 1:
        raise ValueError(f"cylinder needs sides >= 3 and segments >= 1, got {n}, {m}")
    radius, height = _positive(radius, "cylinder radius"), _positive(height, "cylinder height")
    t = 2 * np.pi * np.arange(n) / n
    rings = [np.stack([radius * np.cos(t), radius * np.sin(t), np.full(n, z)], axis=1)
             for z in np.linspace(0.0, height, m + 1)]
    points = np.concatenate(rings)
    faces = [(k * n + i, k * n + (i + 1) % n, (k + 1) * n + (i + 1) % n, (k + 1) * n + i)
             for k in range(m) for i in range(n)]
    if caps:
        faces.append(tuple(range(n - 1, -1, -1)))
        faces.append(tuple(m * n + i for i in range(n)))
    return points, faces


def torus(major_radius=10.0, minor_radius=3.0, sides=8, rings=4):
    """A torus around z: ``sides`` quads around the axis, ``rings`` around the tube (>= 3 each)."""
    n, m = int(sides), int(rings)
    if n < 3 or m < 3:
        raise ValueError(f"torus needs sides >= 3 and rings >= 3, got {n}, {m}")
    big, small = _positive(major_radius, "major radius"), _positive(minor_radius, "minor radius")
    if small >= big:
        raise ValueError(f"minor radius {small} must be below the major radius {big}")
    u = 2 * np.pi * np.arange(n) / n
    v = 2 * np.pi * np.arange(m) / m
    uu, vv = np.meshgrid(u, v, indexing="ij")
    r = big + small * np.cos(vv)
    points = np.stack([r * np.cos(uu), r * np.sin(uu), small * np.sin(vv)], axis=-1).reshape(-1, 3)

    def vid(i, j):
        return (i % n) * m + (j % m)

    faces = [(vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1))
             for i in range(n) for j in range(m)]
    return points, faces


def plane(width=10.0, length=10.0, nx=4, ny=4):
    """A flat grid of ``nx`` x ``ny`` quads in the xy plane, normal +z (an open cage)."""
    nx, ny = int(nx), int(ny)
    if nx < 1 or ny < 1:
        raise ValueError(f"plane needs nx, ny >= 1, got {nx}, {ny}")
    width, length = _positive(width, "plane width"), _positive(length, "plane length")
    xs, ys = np.linspace(0.0, width, nx + 1), np.linspace(0.0, length, ny + 1)
    xx, yy = np.meshgrid(xs, ys, indexing="ij")
    points = np.stack([xx, yy, np.zeros_like(xx)], axis=-1).reshape(-1, 3)

    def vid(i, j):
        return i * (ny + 1) + j

    faces = [(vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1))
             for i in range(nx) for j in range(ny)]
    return points, faces


def make(kind, **params):
    """``(points, faces)`` of the primitive ``kind`` (one of :data:`KINDS`)."""
    builders = {"cube": cube, "cylinder": cylinder, "torus": torus, "plane": plane}
    if kind not in builders:
        raise ValueError(f"unknown cage primitive {kind!r}; use one of {KINDS}")
    return builders[kind](**params)


def _positive(value, what):
    value = float(value)
    if not (np.isfinite(value) and value > 0):
        raise ValueError(f"{what} must be a positive number, got {value}")
    return value
