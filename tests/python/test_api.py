"""alhazen.solve / classify / flag_names: shapes, broadcasting, dtypes, errors, hand-derived values."""
import math
from fractions import Fraction

import numpy as np
import pytest

import alhazen
from conftest import exact_value, round_down, round_up


def test_status_and_flag_tables():
    # types.hpp: reflects=0, shadowed=1, invalid=2; flags bit k in canonical order.
    assert alhazen.STATUS == {0: "reflects", 1: "shadowed", 2: "invalid", 255: "error"}
    assert alhazen.FLAGS["light_not_outside"] == 1 and alhazen.FLAGS["multiple_root"] == 512
    assert alhazen.flag_names(768) == ["pole", "multiple_root"]
    assert alhazen.FLAGS["undecided"] == 1024  # the ellipsoid solver's (docs/ellipsoid.md §6)
    assert alhazen.flag_names(0) == []
    with pytest.raises(ValueError):
        alhazen.flag_names(1 << 12)
    assert len(alhazen.FAMILIES) == 26 and alhazen.FAMILIES[0] == "generic_near"


def test_single_query_shapes_and_exact_symmetric_answer():
    # S and L mirror images about the z axis: N is the pole (0, 0, 1) exactly.
    r = alhazen.solve((3.0, 0.0, 4.0), (-3.0, 0.0, 4.0), enclosure_text=True)
    assert len(r) == 1
    assert r.status.dtype == np.uint8 and r.status.shape == (1,)
    assert r.flags.dtype == np.uint16 and r.flags.shape == (1,)
    assert r.n.dtype == np.float64 and r.n.shape == (1, 3)
    assert r.lo.shape == (1, 3) and r.hi.shape == (1, 3) and r.exact.dtype == np.bool_
    assert r.status[0] == alhazen.REFLECTS and r.flags[0] == 0
    assert r.n.tolist() == [[0.0, 0.0, 1.0]]
    assert bool(r.exact[0])
    assert r.lo.tolist() == [[0.0, 0.0, 1.0]] and r.hi.tolist() == [[0.0, 0.0, 1.0]]
    assert r.enclosure_text.shape == (1, 3, 2)
    assert exact_value(r.enclosure_text[0, 2, 0]) == 1 and exact_value(r.enclosure_text[0, 2, 1]) == 1
    assert r.errors == []


def test_parallel_antiparallel_invalid_hand_derived():
    # parallel: S = 2L direction -> N = (0,0,1); antiparallel -> shadowed; R <= 0 -> invalid.
    S = np.array([[0.0, 0.0, 4.0], [0.0, 0.0, -3.0], [0.0, 0.0, 4.0], [0.0, 0.0, 0.5]])
    L = np.array([[0.0, 0.0, 2.0], [0.0, 0.0, 3.0], [0.0, 0.0, 2.0], [0.0, 0.0, 2.0]])
    radius = np.array([1.0, 1.0, -1.0, 1.0])
    r = alhazen.solve(S, L, radius=radius)
    assert r.status.tolist() == [0, 1, 2, 2]
    assert alhazen.flag_names(r.flags[0]) == ["parallel"]
    assert "antiparallel" in alhazen.flag_names(r.flags[1])
    assert "bad_radius" in alhazen.flag_names(r.flags[2])
    assert "receiver_inside" in alhazen.flag_names(r.flags[3])
    assert r.n[0].tolist() == [0.0, 0.0, 1.0] and bool(r.exact[0])
    assert np.isnan(r.n[1:]).all() and np.isnan(r.lo[1:]).all() and np.isnan(r.hi[1:]).all()
    assert not r.exact[1:].any()
    c = alhazen.classify(S, L, radius=radius)
    assert c.status.tolist() == [0, 1, 2, 2] and c.flags.tolist() == r.flags.tolist()
    assert c.status.dtype == np.uint8 and c.flags.dtype == np.uint16


def test_broadcasting_rows_and_scalars():
    rng = np.random.default_rng(1)
    S = rng.uniform(1.5, 3.0, size=(50, 3))
    L = np.array([0.5, -2.0, 1.5])
    full = alhazen.solve(S, np.tile(L, (50, 1)), np.zeros((50, 3)), np.ones(50))
    bc = alhazen.solve(S, L)
    for a, b in ((full.n, bc.n), (full.lo, bc.lo), (full.hi, bc.hi)):
        assert np.array_equal(a, b, equal_nan=True)
    assert np.array_equal(full.status, bc.status) and np.array_equal(full.flags, bc.flags)
    one = alhazen.solve(S[7], L)
    assert np.array_equal(one.n[0], bc.n[7], equal_nan=True)
    # a row count of 1 broadcasts against n, other counts do not
    assert len(alhazen.solve(S, L[None, :], radius=np.ones(1))) == 50
    with pytest.raises(ValueError, match="broadcast"):
        alhazen.solve(S, np.tile(L, (49, 1)))
    with pytest.raises(ValueError, match="radius"):
        alhazen.solve(S, L, radius=np.ones(49))


@pytest.mark.parametrize("nbits,scale", [(80, 1.0), (1, 1.0), (7, 1e-300), (200, 1e300), (64, 1e-160)])
def test_enclosure_bounds_are_outward_roundings_of_the_text(nbits, scale):
    rng = np.random.default_rng(2)
    S = rng.uniform(-5, 5, size=(40, 3)) * scale
    L = rng.uniform(-5, 5, size=(40, 3)) * scale
    r = alhazen.solve(S, L, radius=scale, bits=nbits, enclosure_text=True)
    refl = r.status == 0
    assert refl.sum() > 5
    for i in np.nonzero(refl)[0]:
        for k in range(3):
            lo_t, hi_t = r.enclosure_text[i, k]
            lo, hi = exact_value(lo_t), exact_value(hi_t)
            assert lo <= hi and hi - lo <= Fraction(1, 2 ** nbits)
            assert r.lo[i, k] == round_down(lo) and r.hi[i, k] == round_up(hi)
            assert r.lo[i, k] <= r.n[i, k] <= r.hi[i, k]
    assert all(x is None for x in r.enclosure_text[~refl].ravel())


def test_dtypes_float32_int_and_lists_read_exactly():
    S32 = np.array([[2.5, 0.25, 3.0]], dtype=np.float32)
    a = alhazen.solve(S32, np.array([-1, 2, 2], dtype=np.int64))
    b = alhazen.solve([[2.5, 0.25, 3.0]], [-1.0, 2.0, 2.0])
    assert np.array_equal(a.n, b.n) and a.status[0] == 0
    # an integer beyond 2**53 is read exactly (text), not rounded to a double
    big = 2 ** 60 + 1
    c = alhazen.classify([big, 0, 0], [0, 0, 3])
    assert c.status[0] == 0
    with pytest.raises(TypeError):
        alhazen.solve(np.array([1 + 2j, 0, 0]), [0, 0, 3.0])
    with pytest.raises(TypeError):
        alhazen.solve(np.array([True, False, True]), [0, 0, 3.0])


def test_text_input_exact_and_double_modes():
    # "0.1" exact is 1/10; numbers="double" reads the double nearest to 0.1.
    S = ["0.1", "0", "3"]
    L = ["1/3", "-2", "2"]
    ex = alhazen.solve(S, L, enclosure_text=True)
    ex2 = alhazen.solve(["1/10", "0", "3"], ["1/3", "-2", "2"], enclosure_text=True)
    assert ex.status[0] == 0 and np.array_equal(ex.n, ex2.n)
    assert ex.enclosure_text.tolist() == ex2.enclosure_text.tolist()
    dbl = alhazen.solve(S, ["0x1.5555555555555p-2", "-2", "2"], numbers="double")
    fl = alhazen.solve([0.1, 0.0, 3.0], [1 / 3, -2.0, 2.0])
    assert np.array_equal(dbl.n, fl.n)
    # 1/3 in double mode is the double nearest to 1/3
    dbl2 = alhazen.solve(S, L, numbers="double")
    assert np.array_equal(dbl2.n, fl.n)
    # a list mixing text and floats keeps each float's exact value (not its repr text)
    lm = alhazen.solve(["0.1", 0.0, 3.0], [1 / 3, "-2", 2.0], numbers="exact", enclosure_text=True)
    lx = alhazen.solve(["1/10", "0", "3"], [(1 / 3).hex(), "-2", "2"], enclosure_text=True)
    assert lm.enclosure_text.tolist() == lx.enclosure_text.tolist()
    # mixing text and floats
    mix = alhazen.solve(np.array(["0.1", "0", "3"]), np.array([1 / 3, -2.0, 2.0]), numbers="double")
    assert np.array_equal(mix.n, fl.n)


def test_errors_name_record_and_field():
    with pytest.raises(ValueError, match=r"record 1: field ly"):
        alhazen.solve([["1", "2", "3"], ["1", "2", "3"]], [["4", "5", "6"], ["4", "1/0", "6"]])
    with pytest.raises(ValueError, match="record 0: input sx is NaN"):
        alhazen.solve([math.nan, 2.0, 3.0], [4.0, 5.0, 6.0])
    with pytest.raises(ValueError, match="record 2: input ly is infinite"):
        alhazen.solve(np.ones((3, 3)) * 3, [[4.0, 5.0, 6.0], [4.0, 5.0, 6.0], [4.0, math.inf, 6.0]])
    with pytest.raises(ValueError, match="record 1: input r is NaN"):
        alhazen.classify([3.0, 2.0, 3.0], [4.0, 5.0, 6.0], radius=[1.0, math.nan])
    with pytest.raises(ValueError, match="bits"):
        alhazen.solve([1.0, 2.0, 3.0], [4.0, 5.0, 6.0], bits=0)
    with pytest.raises(ValueError, match="bits"):
        alhazen.solve([1.0, 2.0, 3.0], [4.0, 5.0, 6.0], bits=alhazen.MAX_BITS + 1)
    with pytest.raises(ValueError, match="path"):
        alhazen.solve([1.0, 2.0, 3.0], [4.0, 5.0, 6.0], path="quick")
    with pytest.raises(ValueError, match="numbers"):
        alhazen.solve(["1", "2", "3"], [4.0, 5.0, 6.0], numbers="float")
    with pytest.raises(ValueError, match=r"\(3,\) or \(n, 3\)"):
        alhazen.solve(np.ones((4, 2)), [4.0, 5.0, 6.0])
    with pytest.raises(ValueError, match="ASCII"):
        alhazen.solve(["1", "2", "3\u00e9"], [4.0, 5.0, 6.0])
    with pytest.raises(ValueError, match="threads"):
        alhazen.solve([1.0, 2.0, 3.0], [4.0, 5.0, 6.0], threads=-1)


def test_per_record_failure_is_status_255_with_its_message():
    # the fast path takes binary64 inputs only: a rational input fails that record alone
    r = alhazen.solve([["1/3", "2", "3"], ["1", "2", "3"]], ["4", "5", "6"], path="fast")
    assert r.status.tolist() == [255, 0]
    assert len(r.errors) == 1 and r.errors[0][0] == 0 and "binary64" in r.errors[0][1]
    assert np.isnan(r.n[0]).all() and r.flags[0] == 0 and not np.isnan(r.n[1]).any()
    assert r.status_names() == ["error", "reflects"]


def test_empty_input_gives_empty_arrays():
    r = alhazen.solve(np.empty((0, 3)), np.empty((0, 3)))
    assert len(r) == 0 and r.n.shape == (0, 3) and r.status.shape == (0,)


def test_fast_path_has_no_bounds_but_exact_status():
    rng = np.random.default_rng(3)
    S = rng.uniform(-4, 4, size=(200, 3))
    L = rng.uniform(-4, 4, size=(200, 3))
    f = alhazen.solve(S, L, path="fast")
    c = alhazen.solve(S, L)
    assert np.array_equal(f.status, c.status) and np.array_equal(f.flags, c.flags)
    assert np.isnan(f.lo).all() and np.isnan(f.hi).all()
    refl = c.status == 0
    # the fast N is close to the certified one (docs/paths.md bounds it; 1e-9 is loose)
    assert np.allclose(f.n[refl], c.n[refl], rtol=0, atol=1e-9)


def test_thread_count_does_not_change_answers():
    rng = np.random.default_rng(4)
    S = rng.uniform(-4, 4, size=(300, 3))
    L = rng.uniform(-4, 4, size=(300, 3))
    a = alhazen.solve(S, L, threads=1, enclosure_text=True)
    b = alhazen.solve(S, L, threads=7, enclosure_text=True)
    assert np.array_equal(a.n, b.n, equal_nan=True) and a.enclosure_text.tolist() == b.enclosure_text.tolist()


def test_generate_arguments_rejected():
    with pytest.raises(ValueError, match="families"):
        alhazen.generate(["no_such_family"], count=1)
    with pytest.raises(ValueError, match="shard"):
        alhazen.generate(count=1, shard=(3, 2))
    with pytest.raises(ValueError, match="count"):
        alhazen.generate(count=0)
    with pytest.raises(ValueError, match="path"):
        alhazen.generate(count=1, path="fast")
    # The arrays describe spheres: the ellipsoid families (schema 2) go through generate_file.
    with pytest.raises(ValueError, match="wgs84_leo is an ellipsoid family: use generate_file"):
        alhazen.generate("wgs84_leo", count=1)


def test_stub_declares_every_public_name():
    import ast
    import os
    pkg = os.path.dirname(alhazen.__file__)
    for mod, stub in ((alhazen, "__init__.pyi"), (None, "dask.pyi")):
        tree = ast.parse(open(os.path.join(pkg, stub)).read())
        names = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
        names |= {t.id for n in tree.body if isinstance(n, ast.AnnAssign) for t in [n.target]}
        if mod is not None:
            assert set(mod.__all__) <= names, set(mod.__all__) - names
        else:
            assert {"solve", "generate_to_files", "concatenate_files", "RESULT_DTYPE"} <= names
    assert os.path.exists(os.path.join(pkg, "py.typed"))
    for f in (alhazen.solve, alhazen.classify, alhazen.generate, alhazen.generate_file, alhazen.verify,
              alhazen.flag_names, alhazen.SolveResult):
        assert f.__doc__ and len(f.__doc__) > 40


def test_generate_as_pandas_dataframe():
    # pandas is a test dependency (python3-pandas in scripts/install-deps.sh), optional for users
    g = alhazen.generate(families="pole,invalid", count=5, seed=2)
    df = alhazen.generate(families="pole,invalid", count=5, seed=2, frame=True)
    assert len(df) == 10
    assert list(df["family"].astype(str)) == ["pole"] * 5 + ["invalid"] * 5
    assert df["index"].tolist() == list(range(10))
    assert np.array_equal(df[["n_x", "n_y", "n_z"]].to_numpy(), g["n"], equal_nan=True)
    assert np.array_equal(df[["S_x", "S_y", "S_z"]].to_numpy(), g["S"])
    assert df["status"].tolist() == g["status"].tolist() and df["radius"].tolist() == g["radius"].tolist()
    assert (df["status"][5:] == alhazen.INVALID).all()
