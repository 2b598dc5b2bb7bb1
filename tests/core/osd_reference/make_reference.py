"""Write ``reference.npz``: cages refined by OpenSubdiv's own library (libosdCPU 3.5, Debian
``libosd-dev``), read by ``tests/core/test_opensubdiv_reference.py``.

    g++ -O2 -o /tmp/osd_refine tests/core/osd_reference/osd_refine.cpp -losdCPU
    /usr/bin/python3 tests/core/osd_reference/make_reference.py /tmp/osd_refine

Sharpness values are dyadic (exact in OpenSubdiv's float32), so the surfaces must agree to
rounding. Nothing here imports SubdivWorkbench: the cages are stored with the results.
"""

import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
BOUNDARY = {"none": 0, "edge-and-corner": 1, "edge-only": 2}


def grid(m, n, quads, seed):
    rng = np.random.default_rng(seed)
    i, j = np.meshgrid(np.arange(m, dtype=float), np.arange(n, dtype=float), indexing="ij")
    pts = np.stack([i + 0.1 * rng.standard_normal(i.shape), j + 0.1 * rng.standard_normal(i.shape),
                    0.4 * rng.standard_normal(i.shape)], -1).reshape(-1, 3)
    faces = []
    for a in range(m - 1):
        for b in range(n - 1):
            v = a * n + b
            faces += [(v, v + n, v + n + 1, v + 1)] if quads else \
                [(v, v + n, v + n + 1), (v, v + n + 1, v + 1)]
    return pts, faces


def icosahedron(seed):
    p = (1 + 5 ** 0.5) / 2
    pts = np.array([[-1, p, 0], [1, p, 0], [-1, -p, 0], [1, -p, 0], [0, -1, p], [0, 1, p],
                    [0, -1, -p], [0, 1, -p], [p, 0, -1], [p, 0, 1], [-p, 0, -1], [-p, 0, 1]], float)
    pts += 0.15 * np.random.default_rng(seed).standard_normal(pts.shape)
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
             (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
             (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    return pts, faces


def cube(seed):
    pts = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
    pts += 0.1 * np.random.default_rng(seed).standard_normal(pts.shape)
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    return pts, faces


# edge sharpness meeting at vertices with different values (OpenSubdiv's transition weights),
# an infinitely sharp edge ending in darts, semi-sharp corners; grid 5 x 6 (vertex a*6 + b)
GRID_SHARP = {(7, 8): 0.375, (8, 9): 2.25, (9, 10): 1.625, (8, 14): 10.0, (14, 20): 3.0,
              (13, 19): 0.75, (19, 25): 1.25, (15, 16): 1.5}
GRID_CORNER = {21: 0.625, 26: 2.5, 0: 1.25}


def cases():
    out = []
    for scheme, quads in (("loop", False), ("catmull-clark", True)):
        pts, faces = grid(5, 6, quads, seed=1)
        for method, boundary in (("uniform", "edge-only"), ("chaikin", "edge-only"),
                                 ("uniform", "edge-and-corner"), ("chaikin", "none")):
            out.append(dict(scheme=scheme, points=pts, faces=faces, sharpness=GRID_SHARP,
                            corners=GRID_CORNER, boundary=boundary, method=method,
                            holes=[4] if boundary == "edge-only" else []))
    pts, faces = icosahedron(2)
    sharp = {(0, 1): 10.0, (1, 7): 1.75, (7, 0): 0.5, (3, 9): 2.75, (9, 4): 0.25, (4, 3): 1.5}
    for method in ("uniform", "chaikin"):
        out.append(dict(scheme="loop", points=pts, faces=faces, sharpness=sharp,
                        corners={6: 1.5}, boundary="edge-only", method=method, holes=[]))
    pts, faces = cube(3)
    sharp = {(0, 1): 2.5, (1, 3): 0.5, (3, 2): 1.25, (4, 5): 10.0, (5, 7): 10.0}
    for method in ("uniform", "chaikin"):
        out.append(dict(scheme="catmull-clark", points=pts, faces=faces, sharpness=sharp,
                        corners={6: 0.75}, boundary="edge-only", method=method, holes=[]))
    return out


def run(exe, case, levels):
    lines = [f"{int(case['scheme'] == 'loop')} {BOUNDARY[case['boundary']]} "
             f"{int(case['method'] == 'chaikin')} {levels} 1",
             f"{len(case['points'])} {len(case['faces'])}"]
    lines += [" ".join(repr(float(x)) for x in p) for p in case["points"]]
    lines += [f"{len(f)} " + " ".join(map(str, f)) for f in case["faces"]]
    lines += [str(len(case["sharpness"]))] + [f"{a} {b} {s}" for (a, b), s in
                                              case["sharpness"].items()]
    lines += [str(len(case["corners"]))] + [f"{v} {s}" for v, s in case["corners"].items()]
    lines += [f"{len(case['holes'])} " + " ".join(map(str, case["holes"]))]
    res = subprocess.run([exe], input="\n".join(lines) + "\n", capture_output=True, text=True,
                         check=True)
    rows = res.stdout.split("\n")
    n = int(rows[0])
    pts = np.array([r.split() for r in rows[1:1 + n]], float)
    lim = np.array([r.split() for r in rows[1 + n:1 + 2 * n]], float)
    normal = np.cross(lim[:, 3:6], lim[:, 6:9])
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    holes = int(res.stderr.split()[1])
    return pts, lim[:, :3], normal, holes


def main(exe):
    levels = 2
    data = {"count": len(cases()), "levels": levels}
    for k, case in enumerate(cases()):
        pts, lim, normal, holes = run(exe, case, levels)
        sizes = [len(f) for f in case["faces"]]
        pairs = np.array(list(case["sharpness"]), dtype=np.int64).reshape(-1, 2)
        data.update({
            f"{k}/scheme": case["scheme"], f"{k}/boundary": case["boundary"],
            f"{k}/method": case["method"], f"{k}/cage_points": case["points"],
            f"{k}/face_sizes": np.array(sizes), f"{k}/face_indices": np.concatenate(
                [np.array(f) for f in case["faces"]]),
            f"{k}/sharp_pairs": pairs, f"{k}/sharp_values": np.array(
                list(case["sharpness"].values())),
            f"{k}/corner_ids": np.array(list(case["corners"]), dtype=np.int64),
            f"{k}/corner_values": np.array(list(case["corners"].values())),
            f"{k}/holes": np.array(case["holes"], dtype=np.int64),
            f"{k}/osd_points": pts, f"{k}/osd_limit": lim, f"{k}/osd_normals": normal,
            f"{k}/osd_hole_count": holes})
    np.savez_compressed(os.path.join(HERE, "reference.npz"), **data)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "/tmp/osd_refine")
