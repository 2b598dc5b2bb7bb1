"""Issue 16 targets (figures, not timed tests): B-reps within a tolerance, the Loop B-rep, meshes
by chord deviation against uniform levels.

    /usr/bin/python3 benchmarks/bench_brep_tolerance.py [--quick]

- rook / bracket, Catmull-Clark at 1e-4 of the size and 0.5 deg: time against the fixed depth-3
  conversion, the depth chosen, the achieved maxima per region;
- the same with random non-uniform cubic knots (no zeros, and about 10 % zeros; fitted faces,
  graded at the extraordinary vertices) and Doo-Sabin: time, faces, achieved maxima, whether
  within (or refused, reported so);
- Loop on tri_blob and the fan-triangulated rook within 1e-4 and 0.5 deg (target <= 10 s for
  the rook): time, faces, achieved maxima, whether within;
- the rook's B-rep meshed by deviation at 1e-4 of its size against the uniform Catmull-Clark limit
  mesh of the same chord deviation (triangle counts; uniform deviation measured at face centres,
  where the chord is farthest from the limit: the distance from the mean of a face's four limit
  corners to the limit point at its centre, the face point one level down).
"""

import argparse
import os
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
FREECAD_LIB = "/usr/lib/freecad-python3/lib"
if FREECAD_LIB not in sys.path:
    sys.path.append(FREECAD_LIB)


def _cage(name):
    from SubdivWorkbench.core import io
    return io.read(os.path.join(ROOT, "examples", f"{name}.obj"))


def random_knots(cage, seed=0, zeros=0.1):
    import numpy as np
    rng = np.random.default_rng(seed)
    d = rng.uniform(0.5, 2.0, cage.n_edges)
    d[rng.random(cage.n_edges) < zeros] = 0.0
    return {(int(a), int(b)): float(x) for (a, b), x in zip(cage.edges.tolist(), d)}


def tolerance_rows(names=("bracket", "rook")):
    from SubdivWorkbench.app import brep, brep_fit
    from SubdivWorkbench.core import Cage, CageError
    rows = []
    for name in names:
        cage = _cage(name)
        t0 = time.perf_counter()
        brep.build_shape(cage, "catmull-clark", depth=3)
        base = time.perf_counter() - t0
        for label, scheme, knots in (("uniform", "catmull-clark", None),
                                     ("random cubic knots, no zeros", "nurss-cubic",
                                      random_knots(cage, zeros=0.0)),
                                     ("random cubic knots, 10 % zeros", "nurss-cubic",
                                      random_knots(cage)),
                                     ("doo-sabin", "doo-sabin", None)):
            c = cage if knots is None else Cage(cage.points, [list(f) for f in _faces(cage)],
                                                knots=knots)
            t0 = time.perf_counter()
            try:
                shape, info = brep_fit.build_shape_within(c, scheme)
                took = time.perf_counter() - t0
                row = dict(name=name, case=label, seconds=took, ratio=took / base,
                           within=info["within"], depth=info.get("depth"),
                           regions=info["regions"], valid=shape.isValid(),
                           faces=len(shape.Faces))
                print(f"{name} {label}: {took:.1f} s ({took / base:.2f}x the depth-3 "
                      f"conversion), {row['faces']} faces, valid {row['valid']}, depth "
                      f"{row['depth']}, within {row['within']}: {info['regions']}")
            except CageError as exc:
                row = dict(name=name, case=label, refused=str(exc)[:120])
                print(f"{name} {label}: refused: {str(exc)[:120]}")
            rows.append(row)
    return rows


def _faces(cage):
    o = cage.face_offsets
    return [cage.face_indices[o[i]:o[i + 1]].tolist() for i in range(cage.n_faces)]


def loop_row(name="rook"):
    from SubdivWorkbench.app import brep_fit
    from SubdivWorkbench.core import Cage
    q = _cage(name)
    cage = q if (q.face_sizes == 3).all() else Cage(q.points, q.triangles())
    t0 = time.perf_counter()
    shape, info = brep_fit.build_shape_within(cage, "loop")
    took = time.perf_counter() - t0
    size = cage.bounding_size()
    row = dict(triangles=cage.n_faces, faces=len(shape.Faces), seconds=took, target_s=10.0,
               fit_s=info["patches_s"], sew_s=info["sew_s"], max_dev_rel=info["max_dev"] / size,
               max_angle=info["fit_angle"], max_g1=info["fit_g1"], within=info["within"],
               levels=info["level_counts"], type=shape.ShapeType, valid=shape.isValid(),
               grades=info.get("grade_counts"))
    print(f"Loop {name}: {cage.n_faces} triangles -> {row['faces']} faces ({row['type']}, valid "
          f"{row['valid']}) in {took:.1f} s (fit {row['fit_s']:.1f} s, sewing "
          f"{row['sew_s']:.1f} s; target 10 s); deviation {row['max_dev_rel']:.1e} x size, "
          f"normals {row['max_angle']:.2f} deg, across edges {row['max_g1']:.2f} deg; within "
          f"1e-4 / 0.5 deg: {row['within']}; triangles per level {row['levels']}, fitted "
          f"triangles per graded level {row['grades']}")
    return row


def uniform_deviation(cage, level):
    """Chord deviation of the uniform Catmull-Clark limit mesh at ``level`` (face centres)."""
    import numpy as np
    from scipy.spatial import cKDTree

    from SubdivWorkbench.core import subdivide
    a = subdivide(cage, "catmull-clark", level, limit=True)
    b = subdivide(cage, "catmull-clark", level + 1, limit=True)
    quads = a.face_indices.reshape(-1, 4)
    centres = a.points[quads].mean(axis=1)
    d, _ = cKDTree(b.points).query(centres)
    return float(d.max()), 2 * len(quads)


def mesh_row(rel=1e-4, max_level=5):
    import FreeCAD  # noqa: F401

    from SubdivWorkbench.app import brep, mesh_deviation
    cage = _cage("rook")
    shape, _ = brep.build_shape(cage, "catmull-clark", depth=3)
    size = shape.BoundBox.DiagonalLength
    t0 = time.perf_counter()
    m = mesh_deviation.mesh_by_deviation(shape, deviation=rel * size)
    took = time.perf_counter() - t0
    p, t = mesh_deviation.mesh_arrays(m)
    measured, _ = mesh_deviation.chord_deviation(p, t, shape, samples=500)
    uniform = []
    for level in range(1, max_level + 1):
        dev, tris = uniform_deviation(cage, level)
        uniform.append((level, dev / size, tris))
        if dev <= rel * size:
            break
    need = next((u for u in uniform if u[1] <= rel), None)
    row = dict(deviation_rel=rel, triangles=m.CountFacets, measured_rel=measured / size,
               seconds=took, uniform=uniform, uniform_needed=need)
    print(f"rook mesh by deviation {rel:g} x size: {m.CountFacets} triangles in {took:.1f} s "
          f"(measured chord deviation {measured / size:.1e} x size); uniform levels "
          + ", ".join(f"{lv}: {d:.1e} x size with {n} triangles" for lv, d, n in uniform)
          + (f"; needed level {need[0]}: {need[2] / m.CountFacets:.1f}x the triangles"
             if need else f"; no uniform level up to {max_level} reaches it"))
    return row


def run(quick=False):
    out = {}
    if not quick:
        out["tolerance"] = tolerance_rows()
    out["loop"] = [loop_row("tri_blob"), loop_row("rook")]
    out["mesh"] = mesh_row()
    return out


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="skip the exact-scheme rows")
    run(ap.parse_args().quick)
