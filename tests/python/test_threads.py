"""The GIL is released while the library works: two Python threads are inside C++ at once."""
import threading
import time

import numpy as np

import alhazen


def _queries(n, seed):
    rng = np.random.default_rng(seed)
    return rng.uniform(-6, 6, size=(n, 3)), rng.uniform(-6, 6, size=(n, 3))


def _size_for(seconds):
    S, L = _queries(2000, 9)
    t0 = time.perf_counter()
    alhazen.solve(S, L, threads=1)
    per = (time.perf_counter() - t0) / 2000
    return max(2000, min(400000, int(seconds / per)))


def test_two_threads_overlap_inside_the_library():
    n = _size_for(0.6)
    S, L = _queries(n, 10)
    spans = {}
    expected = alhazen.solve(S, L, threads=1)

    def work(name):
        t0 = time.perf_counter()
        r = alhazen.solve(S, L, threads=1)
        spans[name] = (t0, time.perf_counter(), r)

    t1 = threading.Thread(target=work, args=("a",))
    t2 = threading.Thread(target=work, args=("b",))
    t1.start()
    t2.start()
    # while both solve, this (third) Python thread keeps running Python code
    ticks = []
    while t1.is_alive() or t2.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    t1.join()
    t2.join()
    (a0, a1, ra), (b0, b1, rb) = spans["a"], spans["b"]
    overlap = min(a1, b1) - max(a0, b0)
    shorter = min(a1 - a0, b1 - b0)
    # With the GIL held a thread could not even enter solve() while the other
    # is inside it: the spans would not overlap at all.
    assert overlap > 0.5 * shorter, (a0, a1, b0, b1)
    lo, hi = max(a0, b0) + 0.2 * overlap, min(a1, b1) - 0.2 * overlap
    assert sum(1 for t in ticks if lo < t < hi) >= 3, "the main thread did not run while both solved"
    for r in (ra, rb):
        assert np.array_equal(r.n, expected.n, equal_nan=True)
    print(f"n={n}: spans {a1 - a0:.3f}s and {b1 - b0:.3f}s, overlap {overlap:.3f}s")
