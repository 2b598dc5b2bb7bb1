"""Shared pieces of the document tests (plain unittest, so freecadcmd -t runs them too)."""

import itertools
import unittest

import numpy as np

import FreeCAD

_COUNTER = itertools.count()


class DocCase(unittest.TestCase):
    """A fresh document per test, closed afterwards."""

    def setUp(self):
        self.doc = FreeCAD.newDocument(f"SubdivTest{next(_COUNTER)}")

    def tearDown(self):
        FreeCAD.closeDocument(self.doc.Name)


def mesh_points(mesh):
    return np.array([(p.x, p.y, p.z) for p in mesh.Points], dtype=float).reshape(-1, 3)


def catmull_clark_counts(v, e, face_sizes, levels):
    """(points, triangles) after ``levels`` Catmull-Clark steps, from Euler-style counting:
    an n-gon gives n quads and n inner edges, every edge splits in two, every face and edge adds
    a point: F' = H, E' = 2E + H, V' = V + E + F with H the sum of face sizes."""
    f, h = len(face_sizes), int(sum(face_sizes))
    if levels == 0:
        return v, int(sum(n - 2 for n in face_sizes))
    for _ in range(levels):
        v, e, f = v + e + f, 2 * e + h, h
        h = 4 * f
    return v, 2 * f


def signed_volume(points, triangles):
    v = points[triangles]
    return float(np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum() / 6.0)
