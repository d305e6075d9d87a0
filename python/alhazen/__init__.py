"""alhazen — certified point of reflection on a sphere, for NumPy (docs/python.md).

Every function works on whole arrays: no Python object is made per query
(except the optional enclosure texts), the GIL is released while the C++
library works, and batches run on the library's worker pool.

Inputs broadcast: S and L (and center) are (3,) or (n, 3) arrays, radius a
scalar or an (n,) array; the result has n rows (n = 1 when every input is a
single point).  Numbers are float64 values (read exactly: a double is the
dyadic rational it denotes) or, for values no double equals, text ("0.1",
"1/3", "0x1.8p+1") in arrays of str, read as with the CLI's --numbers
(numbers="exact": the rational the text denotes; "double": the nearest
binary64 value).  Integer arrays are exact too (beyond 2**53 they are read
as text).

Errors: a bad argument (shape, dtype, path, bits outside [1, MAX_BITS], a
NaN or infinite input, unparsable text) raises ValueError (or TypeError)
with the library's message naming the record and field.  A record the
library could not answer inside a batch (memory exhausted, a resource
limit) does not raise: its status is 255 ("error", STATUS[255]) and
``result.errors`` lists (row, message) for each such record.
"""
from __future__ import annotations

import json as _json
import math as _math

import numpy as _np

from . import _core

__all__ = [
    "STATUS", "STATUS_CODES", "FLAGS", "FAMILIES", "MAX_BITS", "REFLECTS", "SHADOWED", "INVALID", "ERROR",
    "SolveResult", "ClassifyResult", "GenerateResult",
    "solve", "classify", "generate", "generate_file", "verify", "flag_names", "version",
]

REFLECTS, SHADOWED, INVALID, ERROR = 0, 1, 2, 255
#: status code -> name (the CLI's names; 255 is a per-record failure).
STATUS = {REFLECTS: "reflects", SHADOWED: "shadowed", INVALID: "invalid", ERROR: "error"}
#: status name -> code.
STATUS_CODES = {v: k for k, v in STATUS.items()}
#: flag name -> bit, in the canonical order (docs/classification.md).
FLAGS = {name: bit for bit, name in _core.FLAGS}
#: the dataset families, in canonical order (generate's `family` codes index it).
FAMILIES = tuple(_core.FAMILIES)
#: the largest accepted `bits`.
MAX_BITS = int(_core.MAX_BITS)

_PATHS = ("certified", "exact", "fast")
_MAX_EXACT_INT = 2 ** 53


def version() -> str:
    """Returns the C++ library's version, "MAJOR.MINOR.PATCH"."""
    return _core.version()


def flag_names(bits) -> list:
    """Returns the names of the flags set in the uint16 bitmask `bits`, in canonical order.

    Raises ValueError when `bits` has a bit that is no flag.
    """
    b = int(bits)
    known = 0
    out = []
    for name, bit in FLAGS.items():
        known |= bit
        if b & bit:
            out.append(name)
    if b < 0 or b & ~known:
        raise ValueError(f"flag bits {b:#x} contain no-flag bits")
    return out


class SolveResult:
    """The answers of solve(), one row per query.

    status : (n,) uint8   codes of STATUS (255: this record failed, see errors)
    flags  : (n,) uint16  bitmask (flag_names)
    n      : (n, 3) float64 N correctly rounded (NaN where there is no N)
    lo, hi : (n, 3) float64 lo <= N <= hi, outward-rounded from the certified
             enclosures (NaN where there is no N, and on the fast path)
    exact  : (n,) bool    N is rational and the enclosures are exact points
    errors : list of (row, message) for records the library could not answer
    enclosure_text : (n, 3, 2) object array of the exact endpoint texts
             (None entries where there is no N), or None unless requested
    """

    __slots__ = ("status", "flags", "n", "lo", "hi", "exact", "errors", "enclosure_text")

    def __init__(self, d):
        self.status = d["status"]
        self.flags = d["flags"]
        self.n = d["n"]
        self.lo = d["lo"]
        self.hi = d["hi"]
        self.exact = d["exact"]
        self.errors = list(d["errors"])
        self.enclosure_text = d.get("enclosure_text")

    def __len__(self):
        return int(self.status.shape[0])

    def status_names(self) -> list:
        """Returns the status name of every row (a list of str)."""
        return [STATUS[int(s)] for s in self.status]

    def __repr__(self):
        counts = {STATUS[int(k)]: int(c) for k, c in zip(*_np.unique(self.status, return_counts=True))}
        return f"<alhazen.SolveResult n={len(self)} {counts}>"


class ClassifyResult:
    """The exact classifications of classify(): status (n,) uint8 and flags (n,) uint16."""

    __slots__ = ("status", "flags")

    def __init__(self, d):
        self.status = d["status"]
        self.flags = d["flags"]

    def __len__(self):
        return int(self.status.shape[0])

    def __repr__(self):
        return f"<alhazen.ClassifyResult n={len(self)}>"


def _rows(a, name, vec):
    src = a
    a = _np.asarray(a)
    if a.dtype.kind == "U" and not isinstance(src, _np.ndarray):
        # a list mixing str and numbers: NumPy would turn the floats into their
        # repr text ("0.1", read as 1/10); keep each float's exact value instead
        obj = _np.array(src, dtype=object)
        if any(not isinstance(v, str) for v in obj.ravel()):
            a = obj
    if vec:
        if a.ndim == 1 and a.shape[0] == 3:
            return a[None, :]
        if a.ndim == 2 and a.shape[1] == 3:
            return a
        raise ValueError(f"{name} must have shape (3,) or (n, 3), not {a.shape}")
    if a.ndim == 0:
        return a.reshape(1)
    if a.ndim == 1:
        return a
    raise ValueError(f"{name} must be a scalar or have shape (n,), not {a.shape}")


def _prepare(S, L, center, radius):
    """Returns (arrays, n, text): the four inputs as row arrays, the row count, and whether text is needed."""
    arrs = [_rows(S, "S", True), _rows(L, "L", True), _rows(center, "center", True), _rows(radius, "radius", False)]
    names = ("S", "L", "center", "radius")
    lens = {a.shape[0] for a in arrs} - {1}
    n = lens.pop() if len(lens) == 1 else 1
    if lens:
        raise ValueError("cannot broadcast row counts " + ", ".join(f"{k}: {a.shape[0]}" for k, a in zip(names, arrs)))
    text = False
    for k, a in zip(names, arrs):
        kind = a.dtype.kind
        if kind in "USO":
            text = True
        elif kind in "iu":
            if a.size and (int(a.min()) < -_MAX_EXACT_INT or int(a.max()) > _MAX_EXACT_INT):
                text = True
        elif kind == "b" or kind not in "f":
            raise TypeError(f"{k} must hold real numbers (float or int) or number text, not dtype {a.dtype}")
    return arrs, n, text


def _as_text(a):
    kind = a.dtype.kind
    if kind == "f":
        return _np.vectorize(lambda v: float(v).hex(), otypes=[object])(a).astype(str)
    if kind in "iu":
        return a.astype(object).astype(str)
    if kind == "O":
        return _np.vectorize(lambda v: v if isinstance(v, str) else (float(v).hex() if isinstance(v, float) else str(v)),
                             otypes=[object])(a).astype(str)
    return a.astype(str)


def _fields(arrs, n):
    cols = []
    for a, vec in zip(arrs, (True, True, True, False)):
        t = _as_text(a)
        t = _np.broadcast_to(t, (n, 3) if vec else (n,))
        cols.append(t if vec else t[:, None])
    try:
        return _np.ascontiguousarray(_np.char.encode(_np.concatenate(cols, axis=1), "ascii"))
    except UnicodeEncodeError as e:
        raise ValueError(f"number text must be ASCII: {e}") from None


_FIELDS = (("sx", "sy", "sz"), ("lx", "ly", "lz"), ("cx", "cy", "cz"), ("r",))


def _doubles(arrs, n):
    """Returns the inputs as contiguous float64 (n, 3)/(n,) arrays; raises ValueError naming the first
    non-finite input (record, field), before any work, as the library's require_finite does."""
    out = []
    for a, vec, names in zip(arrs, (True, True, True, False), _FIELDS):
        a = a.astype(_np.float64, copy=False)
        bad = ~_np.isfinite(a)
        if bad.any():
            idx = _np.argwhere(bad)[0]
            row = int(idx[0])
            field = names[int(idx[1])] if vec else names[0]
            what = "NaN" if _np.isnan(a[tuple(idx)]) else "infinite"
            raise ValueError(f"record {row}: input {field} is {what} (every input must be finite)")
        out.append(_np.ascontiguousarray(_np.broadcast_to(a, (n, 3) if vec else (n,))))
    return out


def _check(path, bits, threads, numbers):
    if path not in _PATHS:
        raise ValueError(f"path must be one of {_PATHS}, not {path!r}")
    if numbers not in ("exact", "double"):
        raise ValueError(f"numbers must be 'exact' or 'double', not {numbers!r}")
    if isinstance(bits, bool) or not isinstance(bits, (int, _np.integer)) or not 1 <= int(bits) <= MAX_BITS:
        raise ValueError(f"bits must be an integer in [1, {MAX_BITS}], not {bits!r}")
    if isinstance(threads, bool) or not isinstance(threads, (int, _np.integer)) or not 0 <= int(threads) < 2 ** 32:
        raise ValueError(f"threads must be an integer >= 0 (0: all cores), not {threads!r}")


def solve(S, L, center=(0.0, 0.0, 0.0), radius=1.0, *, path="certified", bits=64, threads=0,
          numbers="exact", enclosure_text=False) -> SolveResult:
    """Returns the certified reflection point of every query (S, L, center, radius).

    S, L, center: (3,) or (n, 3); radius: scalar or (n,) (broadcast to n rows).
    path: "certified" (default; proven floating point, exact where a proof
    fails), "exact" (same answers, slower) or "fast" (exact status, N
    approximate, no lo/hi).  bits: enclosure width <= 2**-bits, 1 <= bits <=
    MAX_BITS.  threads: worker threads (0: all cores; the answers do not
    depend on it).  numbers: how text inputs are read ("exact" or "double").
    enclosure_text: also return the exact endpoint texts.  See SolveResult.
    """
    _check(path, bits, threads, numbers)
    arrs, n, text = _prepare(S, L, center, radius)
    if text:
        d = _core.solve_text(_fields(arrs, n), numbers, path, int(bits), int(threads), bool(enclosure_text))
    else:
        s, l, c, r = _doubles(arrs, n)
        d = _core.solve_double(s, l, c, r, path, int(bits), int(threads), bool(enclosure_text))
    return SolveResult(d)


def classify(S, L, center=(0.0, 0.0, 0.0), radius=1.0, *, threads=0, numbers="exact") -> ClassifyResult:
    """Returns the exact status and flags of every query (same inputs as solve; no root isolation)."""
    _check("certified", 64, threads, numbers)
    arrs, n, text = _prepare(S, L, center, radius)
    if text:
        d = _core.classify_text(_fields(arrs, n), numbers, int(threads))
    else:
        s, l, c, r = _doubles(arrs, n)
        d = _core.classify_double(s, l, c, r, int(threads))
    return ClassifyResult(d)


def _families_arg(families):
    if families is None:
        return "all"
    if isinstance(families, str):
        return families
    return ",".join(str(f) for f in families)


def _shard_arg(shard):
    try:
        k, n = (int(x) for x in shard)
    except (TypeError, ValueError):
        raise ValueError(f"shard must be a pair (k, n), not {shard!r}") from None
    if not 1 <= k <= n:
        raise ValueError(f"shard must be (k, n) with 1 <= k <= n, not {shard!r}")
    return k, n


class GenerateResult(dict):
    """The records of generate(), as a dict of NumPy arrays, one row per record.

    index (global record number), family (codes into FAMILIES), family_index,
    S, L, center (n, 3), radius (n,), and the certified answers status,
    flags, n, lo, hi, exact as in SolveResult; errors lists failed records.
    """

    def family_names(self) -> list:
        """Returns the family name of every record."""
        return [FAMILIES[int(f)] for f in self["family"]]

    def to_pandas(self):
        """Returns a pandas DataFrame (one row per record; vectors split into _x/_y/_z columns).

        Raises ImportError when pandas is not installed (Debian python3-pandas).
        """
        import pandas as pd  # noqa: PLC0415 — optional dependency

        cols = {"index": self["index"],
                "family": pd.Categorical.from_codes(self["family"].astype(_np.int64), categories=list(FAMILIES)),
                "family_index": self["family_index"]}
        for key in ("S", "L", "center"):
            for j, ax in enumerate("xyz"):
                cols[f"{key}_{ax}"] = self[key][:, j]
        cols["radius"] = self["radius"]
        cols["status"] = self["status"]
        cols["flags"] = self["flags"]
        for key in ("n", "lo", "hi"):
            for j, ax in enumerate("xyz"):
                cols[f"{key}_{ax}"] = self[key][:, j]
        cols["exact"] = self["exact"]
        return pd.DataFrame(cols)


def generate(families=None, count=1000, seed=1, shard=(1, 1), *, path="certified", bits=64, threads=0,
             frame=False):
    """Returns the certified reference dataset (the records `alhazen generate` writes) as arrays.

    families: names or groups (list or comma-separated str; None = all);
    count: records per family; seed; shard=(k, n): only shard k of n (the
    global record range [floor((k-1)T/n), floor(kT/n)) of T records).
    frame=True returns a pandas DataFrame instead (GenerateResult.to_pandas).
    """
    _check(path, bits, threads, "exact")
    if path == "fast":
        raise ValueError("generate takes path 'certified' or 'exact'")
    k, n = _shard_arg(shard)
    if int(count) < 1:
        raise ValueError(f"count must be at least 1, not {count!r}")
    d = _core.generate_arrays(_families_arg(families), int(count), int(seed), k, n, path, int(bits), int(threads))
    r = GenerateResult(d)
    r["errors"] = list(d["errors"])
    return r.to_pandas() if frame else r


def generate_file(file, families=None, count=1000, seed=1, shard=(1, 1), *, format="jsonl", path="certified",
                  bits=64, threads=0) -> dict:
    """Writes shard k of n of the dataset to `file` (the bytes of `alhazen generate --shard k/n`).

    The file is written to file + ".tmp" and renamed on success; returns a
    summary dict (first, end, total_records, bytes, checksum = XXH3-64 as an integer,
    errors).  Shards 1..n concatenate byte for byte to the unsharded file.
    """
    import os  # noqa: PLC0415

    _check(path, bits, threads, "exact")
    k, n = _shard_arg(shard)
    if int(count) < 1:
        raise ValueError(f"count must be at least 1, not {count!r}")
    return _core.generate_file(os.fspath(file), _families_arg(families), int(count), int(seed), k, n, format, path,
                               int(bits), int(threads))


def verify(dataset, n, status, *, implementation="python", max_ulps=None, max_misclassified=None) -> dict:
    """Returns the report of checking answers against a certified dataset, as a dict.

    The dict is the JSON report of `alhazen verify --report-json` (schema
    and keys in docs/datasets.md).  dataset: path of a JSONL or CSV dataset;
    n: (m, 3) float64 answers; status: (m,) codes (0 reflects, 1 shadowed,
    2 invalid, 3 none = "no reflection" without a reason) or names, one per
    dataset record that is not an error record, in dataset order.
    max_ulps: FAIL when an N is more than this many ulps off; max_misclassified:
    FAIL when more answers than this have the wrong status (defaults: no
    limit, as the CLI's --max-ulps and --max-misclassified).
    """
    import os  # noqa: PLC0415

    st = _np.asarray(status)
    if st.dtype.kind in "USO":
        names = {"reflects": 0, "shadowed": 1, "invalid": 2, "none": 3}
        try:
            st = _np.array([names[str(x)] for x in st.ravel()], dtype=_np.uint8)
        except KeyError as e:
            raise ValueError(f"unknown status {e.args[0]!r} (reflects, shadowed, invalid, none)") from None
    elif st.dtype.kind in "iu":
        if st.size and (st.min() < 0 or st.max() > 3):
            raise ValueError("status codes must be 0 reflects, 1 shadowed, 2 invalid or 3 none")
        st = st.astype(_np.uint8)
    else:
        raise TypeError(f"status must be integer codes or names, not dtype {st.dtype}")
    nn = _np.ascontiguousarray(_np.asarray(n, dtype=_np.float64))
    if nn.ndim == 1 and nn.shape == (3,) and st.ndim == 1 and st.shape[0] == 1:
        nn = nn[None, :]
    if st.ndim != 1 or nn.shape != (st.shape[0], 3):
        raise ValueError(f"n must have shape (m, 3) and status (m,); got {nn.shape} and {st.shape}")
    limit = (2 ** 64 - 1) if max_ulps is None else int(max_ulps)
    mis = (2 ** 64 - 1) if max_misclassified is None else int(max_misclassified)
    text = _core.verify_arrays(os.fspath(dataset), st, nn, str(implementation), limit, mis)
    return _json.loads(text)
