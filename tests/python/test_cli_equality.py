"""The module against the CLI (an independent front end of the same library) on every family.

The expected values come from the CLI's JSON Lines, parsed here with plain
Python (hex floats and enclosure endpoints read as exact Fractions).
"""
import json

import numpy as np
import pytest

import alhazen
from conftest import exact_value, round_down, round_up

SEED = 11
COUNT = 4


def bits(x):
    return np.asarray(x, dtype=np.float64).view(np.uint64)


def f64(text):
    v = exact_value(text)
    d = float(v)
    assert v == d, f"{text} is not a double"
    return d


@pytest.fixture(scope="module")
def cli_records(cli):
    out = cli("generate", "--families", "all", "--count", str(COUNT), "--seed", str(SEED), "--threads", "2")
    recs = [json.loads(line) for line in out.splitlines() if line.strip()]
    assert len(recs) == COUNT * 26
    return recs


@pytest.fixture(scope="module")
def py_records():
    return alhazen.generate(count=COUNT, seed=SEED, threads=2)


def test_generate_equals_cli_on_every_family(cli_records, py_records):
    g = py_records
    assert sorted({r["family"] for r in cli_records}) == sorted(alhazen.FAMILIES)
    assert g["index"].tolist() == [r["index"] for r in cli_records]
    assert g.family_names() == [r["family"] for r in cli_records]
    assert g["family_index"].tolist() == [r["family_index"] for r in cli_records]
    for i, r in enumerate(cli_records):
        assert bits(g["S"][i]).tolist() == bits([f64(t) for t in r["s"]]).tolist()
        assert bits(g["L"][i]).tolist() == bits([f64(t) for t in r["l"]]).tolist()
        center = [f64(t) for t in r.get("center", ["0", "0", "0"])]
        assert bits(g["center"][i]).tolist() == bits(center).tolist()
        assert g["radius"][i] == f64(r.get("radius", "1"))
        assert alhazen.STATUS[int(g["status"][i])] == r["status"], r
        assert alhazen.flag_names(g["flags"][i]) == r["flags"], r
        if r["status"] == "reflects":
            assert bits(g["n"][i]).tolist() == bits([f64(t) for t in r["n"]]).tolist(), r
            for k in range(3):
                lo, hi = (exact_value(t) for t in r["enclosure"][k])
                assert g["lo"][i, k] == round_down(lo) and g["hi"][i, k] == round_up(hi), r
            assert bool(g["exact"][i]) == r["exact"]
        else:
            assert np.isnan(g["n"][i]).all()


def test_solve_equals_cli_solve_on_every_family(cli, py_records):
    g = py_records
    lines = []
    for i in range(len(g["index"])):
        vals = list(g["S"][i]) + list(g["L"][i]) + list(g["center"][i]) + [g["radius"][i]]
        lines.append(" ".join(float(v).hex() for v in vals))
    out = cli("solve", "--threads", "2", stdin="\n".join(lines) + "\n")
    recs = [json.loads(line) for line in out.splitlines() if line.strip()]
    assert len(recs) == len(lines)
    r = alhazen.solve(g["S"], g["L"], g["center"], g["radius"], enclosure_text=True)
    for i, rec in enumerate(recs):
        assert alhazen.STATUS[int(r.status[i])] == rec["status"]
        assert alhazen.flag_names(r.flags[i]) == rec["flags"]
        if rec["status"] == "reflects":
            assert bits(r.n[i]).tolist() == bits([f64(t) for t in rec["n"]]).tolist()
            assert [list(p) for p in r.enclosure_text[i]] == rec["enclosure"]
            assert bool(r.exact[i]) == rec["exact"]


def test_text_solve_equals_cli_on_decimal_text(cli):
    # decimals that are not doubles, read exactly by both
    S = [["0.1", "2.7", "1/3"], ["-3.3", "0.01", "4"], ["1e-3", "5", "0.5"]]
    L = [["-1.1", "2", "2.2"], ["2", "-0.7", "1/7"], ["3", "3", "3"]]
    stdin = "".join(" ".join(s + l) + "\n" for s, l in zip(S, L))
    for mode in ("exact", "double"):
        recs = [json.loads(x) for x in cli("solve", "--numbers", mode, stdin=stdin).splitlines()]
        r = alhazen.solve(np.array(S), np.array(L), numbers=mode, enclosure_text=True)
        for i, rec in enumerate(recs):
            assert alhazen.STATUS[int(r.status[i])] == rec["status"]
            if rec["status"] == "reflects":
                assert bits(r.n[i]).tolist() == bits([f64(t) for t in rec["n"]]).tolist()
                assert [list(p) for p in r.enclosure_text[i]] == rec["enclosure"]


def test_certified_equals_exact_on_every_family(py_records):
    g = py_records
    c = alhazen.solve(g["S"], g["L"], g["center"], g["radius"], path="certified")
    e = alhazen.solve(g["S"], g["L"], g["center"], g["radius"], path="exact")
    assert np.array_equal(c.status, e.status) and np.array_equal(c.flags, e.flags)
    assert np.array_equal(bits(c.n), bits(e.n))
    assert np.array_equal(c.exact, e.exact)
    refl = c.status == 0
    for b in (c, e):  # both enclose the same correctly rounded N
        assert (b.lo[refl] <= c.n[refl]).all() and (c.n[refl] <= b.hi[refl]).all()


def test_classify_equals_cli_classify(cli, py_records):
    g = py_records
    lines = []
    for i in range(len(g["index"])):
        vals = list(g["S"][i]) + list(g["L"][i]) + list(g["center"][i]) + [g["radius"][i]]
        lines.append(" ".join(float(v).hex() for v in vals))
    out = cli("classify", stdin="\n".join(lines) + "\n")
    recs = [json.loads(line) for line in out.splitlines() if line.strip()]
    c = alhazen.classify(g["S"], g["L"], g["center"], g["radius"])
    assert [alhazen.STATUS[int(s)] for s in c.status] == [r["status"] for r in recs]
    assert [alhazen.flag_names(f) for f in c.flags] == [r["flags"] for r in recs]


def test_generate_file_and_verify_equal_the_cli(cli, tmp_path):
    ours = tmp_path / "py.jsonl"
    summary = alhazen.generate_file(ours, families="exact", count=3, seed=5)
    theirs = cli("generate", "--families", "exact", "--count", "3", "--seed", "5")
    assert ours.read_text() == theirs
    assert summary["bytes"] == len(theirs.encode()) and summary["first"] == 0
    # shards concatenate to the whole
    parts = []
    for k in (1, 2, 3):
        p = tmp_path / f"part{k}.jsonl"
        alhazen.generate_file(p, families="exact", count=3, seed=5, shard=(k, 3))
        parts.append(p.read_bytes())
    assert b"".join(parts) == theirs.encode()
    # verify: the certified answers, as a dict equal to the CLI's --report-json
    data = tmp_path / "d.jsonl"
    data.write_text(theirs)
    g = alhazen.generate(families="exact", count=3, seed=5)
    rep = alhazen.verify(data, n=g["n"], status=g["status"], implementation="certified")
    report = tmp_path / "r.json"
    cli("verify", str(data), "--implementation", "certified", "--report-json", str(report), "--quiet")
    assert rep == json.loads(report.read_text())
    assert rep["pass"] is True
    # a wrong answer fails with the CLI's reason text
    bad = g["status"].copy()
    bad[0] = 1 if bad[0] != 1 else 0
    rep2 = alhazen.verify(data, n=g["n"], status=bad, max_misclassified=0)
    assert rep2["pass"] is False and len(rep2["reasons"]) == 1 and "misclassified" in rep2["reasons"][0]
    assert sum(f["misclassified"] for f in rep2["families"]) == 1
    rep3 = alhazen.verify(data, n=g["n"], status=bad)
    assert rep3["pass"] is True  # no threshold: counted, not failed (as the CLI)
    with pytest.raises(ValueError, match="answers"):
        alhazen.verify(data, n=g["n"][:-1], status=g["status"][:-1])
    with pytest.raises(ValueError, match="status"):
        alhazen.verify(data, n=g["n"], status=np.full(len(g["status"]), 9))
