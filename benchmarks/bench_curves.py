"""Curve refinement speed: 100,000-point closed polygons, two levels, each scheme."""

import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from SubdivWorkbench.core import curves  # noqa: E402


def run(n=100_000, levels=2, repeat=3):
    P = np.random.default_rng(0).normal(size=(n, 3))
    cases = [("chaikin (degree 2)", 2, None), ("cubic", 3, None),
             ("cubic, intervals", 3, np.random.default_rng(1).uniform(0.0, 2.0, n)),
             ("uniform degree 5", 5, None)]
    for name, degree, intervals in cases:
        best = float("inf")
        for _ in range(repeat):
            t0 = time.perf_counter()
            Q, _ = curves.refine(P, degree, levels, True, intervals)
            best = min(best, time.perf_counter() - t0)
        print(f"curves {name:20} {n:,} points x {levels} levels -> {len(Q):,} in {best:.3f} s")


if __name__ == "__main__":
    run()
