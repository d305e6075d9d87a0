"""alhazen.dask on a real distributed.LocalCluster with 2 worker processes."""
import os
import time

import numpy as np
import pytest

import alhazen
import alhazen.dask as adask
import dask.array as da
from distributed import Client, LocalCluster


@pytest.fixture(scope="module")
def client():
    t0 = time.perf_counter()
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=40)
    c = Client(cluster)
    c.wait_for_workers(2, timeout=60)
    print(f"cluster up in {time.perf_counter() - t0:.1f}s")
    yield c
    c.close()
    cluster.close()


def test_cluster_has_two_worker_processes(client):
    pids = client.run(os.getpid)
    assert len(pids) == 2 and len(set(pids.values())) == 2 and os.getpid() not in pids.values()


def test_dask_solve_equals_in_process_for_any_chunking(client):
    g = alhazen.generate(count=40, seed=21)  # 1040 records, every family
    ref = alhazen.solve(g["S"], g["L"], g["center"], g["radius"])
    got = []
    for chunk in (97, 400, 1040):
        S = da.from_array(g["S"], chunks=(chunk, 3))
        L = da.from_array(g["L"], chunks=(chunk, 3))
        C = da.from_array(g["center"], chunks=(chunk, 3))
        R = da.from_array(g["radius"], chunks=(chunk,))
        out = adask.solve(S, L, C, R)
        res = client.compute(out).result()
        got.append(res)
        assert np.array_equal(res["status"], ref.status) and np.array_equal(res["flags"], ref.flags)
        for k in ("n", "lo", "hi"):
            assert np.array_equal(res[k].view(np.uint64), getattr(ref, k).view(np.uint64))
        assert np.array_equal(res["exact"], ref.exact)
    # broadcast (3,) light and scalar radius
    out = adask.solve(da.from_array(g["S"][:300], chunks=(64, 3)), (0.5, -2.0, 7.0))
    res = client.compute(out).result()
    ref2 = alhazen.solve(g["S"][:300], (0.5, -2.0, 7.0))
    assert np.array_equal(res["n"], ref2.n, equal_nan=True)


def test_generate_to_files_shards_concatenate_to_the_cli_output(client, tmp_path, cli):
    t0 = time.perf_counter()
    summaries = adask.generate_to_files(tmp_path, families="all", count=60, seed=3, shards=5, client=client)
    seconds = time.perf_counter() - t0
    assert [s["path"] for s in summaries] == [str(tmp_path / f"shard-{k}-of-5.jsonl") for k in range(1, 6)]
    whole = tmp_path / "whole.jsonl"
    n = adask.concatenate_files([s["path"] for s in summaries], whole)
    expected = cli("generate", "--families", "all", "--count", "60", "--seed", "3").encode()
    assert whole.read_bytes() == expected and n == len(expected)
    assert sum(s["end"] - s["first"] for s in summaries) == 60 * 26
    print(f"dask generate_to_files: 2 workers, {60 * 26} records, 5 shards, {seconds:.2f}s")
    # CSV: only shard 1 has the header
    csum = adask.generate_to_files(tmp_path, families="exact", count=7, seed=4, shards=3, client=client,
                                   format="csv", prefix="c")
    cat = b"".join(open(s["path"], "rb").read() for s in csum)
    assert cat == cli("generate", "--families", "exact", "--count", "7", "--seed", "4", "--format", "csv").encode()
