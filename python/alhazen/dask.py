"""alhazen.dask — the solver and the dataset generator on Dask (docs/python.md, docs/datasets.md).

solve(): blockwise over row chunks of dask arrays; each record's answer
depends only on that record, so the results are the same for every
chunking and every scheduler (threads, processes, a distributed cluster).
generate_to_files(): one task per shard, each writing
`alhazen generate --shard k/n`'s bytes to its own file; the shards
concatenate byte for byte to the unsharded dataset (concatenate_files).
Degenerate cases: zero rows give empty arrays; a failed record has status
255 (its message is not carried through Dask; solve it again in process to
read it).
"""
from __future__ import annotations

import os

import numpy as np

import alhazen

#: the record dtype of one solved block (fields as in alhazen.SolveResult).
RESULT_DTYPE = np.dtype([("status", "u1"), ("flags", "u2"), ("n", "f8", (3,)), ("lo", "f8", (3,)),
                         ("hi", "f8", (3,)), ("exact", "?")])


def _solve_block(s, l, c, r, path, bits, threads):
    res = alhazen.solve(s, l, c, r[:, 0], path=path, bits=bits, threads=threads)
    out = np.empty(len(res), dtype=RESULT_DTYPE)
    out["status"] = res.status
    out["flags"] = res.flags
    out["n"] = res.n
    out["lo"] = res.lo
    out["hi"] = res.hi
    out["exact"] = res.exact
    return out


def solve(S, L, center=(0.0, 0.0, 0.0), radius=1.0, *, path="certified", bits=64, threads=1) -> dict:
    """Returns the lazy answers for dask (or NumPy) arrays, as a dict of dask arrays.

    Inputs and broadcasting as alhazen.solve (float64 only); the rows are
    chunked like S (or L); `threads` is per task (default 1: Dask supplies
    the parallelism).  Keys: status, flags, n, lo, hi, exact.
    """
    import dask.array as da  # noqa: PLC0415

    alhazen._check(path, bits, threads, "exact")
    arrs = []
    for a, name in ((S, "S"), (L, "L"), (center, "center")):
        a = da.asarray(a).astype(np.float64)
        if a.ndim == 1:
            a = a[None, :]
        if a.ndim != 2 or a.shape[1] != 3:
            raise ValueError(f"{name} must have shape (3,) or (n, 3), not {a.shape}")
        arrs.append(a)
    r = da.asarray(radius).astype(np.float64)
    if r.ndim == 0:
        r = r[None]
    if r.ndim != 1:
        raise ValueError(f"radius must be a scalar or have shape (n,), not {r.shape}")
    n = max(a.shape[0] for a in arrs + [r])
    if {a.shape[0] for a in arrs + [r]} - {1, n}:
        raise ValueError("cannot broadcast the row counts of S, L, center and radius")
    base = next((a for a in arrs if a.shape[0] == n), r)
    rows = base.chunks[0]
    arrs = [da.broadcast_to(a, (n, 3)).rechunk((rows, 3)) for a in arrs]
    r = da.broadcast_to(r, (n,)).rechunk((rows,))
    rec = da.map_blocks(_solve_block, arrs[0], arrs[1], arrs[2], r[:, None], path, int(bits), int(threads),
                        dtype=RESULT_DTYPE, drop_axis=1, chunks=(rows,))
    out = {}
    for key in ("status", "flags", "exact"):
        out[key] = rec.map_blocks(lambda b, k=key: b[k], dtype=RESULT_DTYPE[key])
    for key in ("n", "lo", "hi"):
        out[key] = rec.map_blocks(lambda b, k=key: b[k], dtype=np.float64, new_axis=1, chunks=(rows, (3,)))
    return out



def _shard_task(file, families, count, seed, k, n, fmt, path, bits, threads):
    return alhazen.generate_file(file, families, count, seed, (k, n), format=fmt, path=path, bits=bits,
                                 threads=threads)


def generate_to_files(directory, families=None, count=1000, seed=1, shards=2, *, client=None, format="jsonl",
                      path="certified", bits=64, threads=1, prefix="shard") -> list:
    """Writes the dataset as `shards` files in `directory`, one Dask task per shard; returns their summaries.

    File k (1-based) is <prefix>-<k>-of-<shards>.<format> and holds exactly
    the bytes of `alhazen generate --shard k/shards`; concatenated in order
    (concatenate_files) they equal the unsharded output byte for byte.
    client: a distributed.Client (default: dask's current scheduler).
    Returns the list of summaries (dict per shard, in shard order, with
    "path"), as alhazen.generate_file returns them.
    """
    import dask  # noqa: PLC0415

    shards = int(shards)
    if shards < 1:
        raise ValueError(f"shards must be at least 1, not {shards}")
    directory = os.fspath(directory)
    fams = alhazen._families_arg(families)
    width = len(str(shards))
    tasks = []
    for k in range(1, shards + 1):
        f = os.path.join(directory, f"{prefix}-{k:0{width}d}-of-{shards}.{format}")
        tasks.append(dask.delayed(_shard_task, pure=False)(f, fams, int(count), int(seed), k, shards, format, path,
                                                           int(bits), int(threads)))
    if client is not None:
        return list(client.gather(client.compute(tasks)))
    return list(dask.compute(*tasks))


def concatenate_files(paths, out) -> int:
    """Writes the files `paths` one after the other to `out`; returns the bytes written."""
    total = 0
    with open(out, "wb") as o:
        for p in paths:
            with open(p, "rb") as f:
                while True:
                    b = f.read(1 << 20)
                    if not b:
                        break
                    o.write(b)
                    total += len(b)
    return total
