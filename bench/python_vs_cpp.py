#!/usr/bin/env python3
"""NumPy alhazen.solve vs the C++ batch API on the same queries, same run (issue 10, docs/python.md).

Usage: PYTHONPATH=<build>/python python3 bench/python_vs_cpp.py [--n 1000000] [--threads 0] [--repeat 1]

Prints the wall time of alhazen.solve (NumPy in, every output array out,
including lo/hi from the enclosures) and of solve_batch alone (timed inside
C++ on the same queries: alhazen._core.time_solve_batch), and their ratio.
The queries: S and L uniform in [-10, 10]^3 on the unit sphere (a mix of
reflecting, shadowed and invalid records), seed fixed.
"""
import argparse
import time

import numpy as np

import alhazen
from alhazen import _core


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--path", default="certified")
    a = ap.parse_args()
    rng = np.random.default_rng(12345)
    S = rng.uniform(-10, 10, size=(a.n, 3))
    L = rng.uniform(-10, 10, size=(a.n, 3))
    C = np.zeros((a.n, 3))
    R = np.ones(a.n)
    py_t, cpp_t = [], []
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        r = alhazen.solve(S, L, C, R, path=a.path, threads=a.threads)
        py_t.append(time.perf_counter() - t0)
        cpp_t.append(_core.time_solve_batch(S, L, C, R, a.path, 64, a.threads))
    counts = {alhazen.STATUS[int(k)]: int(c) for k, c in zip(*np.unique(r.status, return_counts=True))}
    print(f"queries: {a.n} ({counts}), path {a.path}, threads {a.threads or 'all'}, repeat {a.repeat}")
    print(f"alhazen.solve (NumPy)      : {min(py_t):.3f} s  ({a.n / min(py_t):,.0f} queries/s)")
    print(f"solve_batch (C++, timed in): {min(cpp_t):.3f} s  ({a.n / min(cpp_t):,.0f} queries/s)")
    print(f"ratio NumPy / C++          : {min(py_t) / min(cpp_t):.3f}")


if __name__ == "__main__":
    main()
