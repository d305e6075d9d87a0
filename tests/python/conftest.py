"""pytest setup for the Python module tests (tests/python, docs/python.md).

CTest runs these with ALHAZEN_BUILD_DIR (the build tree: the package is in
<build>/python, the CLI is <build>/alhazen).  A missing build, module or
dependency is an error, never a skip.  Every test writes only inside
pytest's tmp_path.
"""
import os
import subprocess
import sys
from fractions import Fraction
import math

import pytest

BUILD = os.environ.get("ALHAZEN_BUILD_DIR")
if not BUILD:
    raise RuntimeError("ALHAZEN_BUILD_DIR is not set: run the Python tests through ctest (README)")
PYDIR = os.path.abspath(os.path.join(BUILD, "python"))
sys.path.insert(0, PYDIR)
# Worker processes (dask.distributed) import the package too.
os.environ["PYTHONPATH"] = PYDIR + (os.pathsep + os.environ["PYTHONPATH"] if os.environ.get("PYTHONPATH") else "")
CLI = os.path.abspath(os.environ.get("ALHAZEN_CLI") or os.path.join(BUILD, "alhazen"))
if not os.access(CLI, os.X_OK):
    raise RuntimeError(f"the alhazen CLI is not at {CLI}")


@pytest.fixture(scope="session")
def cli():
    """Returns a function running the CLI with arguments (and stdin text); returns stdout, checks the exit status."""
    def run(*args, stdin=None, expect=0):
        p = subprocess.run([CLI, *args], input=stdin, capture_output=True, text=True)
        assert p.returncode == expect, f"alhazen {' '.join(args)} exited {p.returncode}: {p.stderr}"
        return p.stdout
    return run


def exact_value(text):
    """Returns the exact Fraction of an enclosure endpoint or input text: hex float (any digits), integer or p/q.

    Independent of the library: plain Python arithmetic.
    """
    t = text.strip()
    if "/" in t:
        p, q = t.split("/")
        return Fraction(int(p), int(q))
    neg = t.startswith("-")
    if t[:1] in "+-":
        t = t[1:]
    if t.lower().startswith("0x"):
        body = t[2:]
        exp = 0
        if "p" in body.lower():
            i = body.lower().index("p")
            body, exp = body[:i], int(body[i + 1:])
        if "." in body:
            ip, fp = body.split(".")
        else:
            ip, fp = body, ""
        mant = int((ip or "0") + fp, 16)
        v = Fraction(mant) * Fraction(2) ** (exp - 4 * len(fp))
    else:
        v = Fraction(t)
    return -v if neg else v


def round_down(v: Fraction) -> float:
    """Returns the largest double <= v (Fraction -> float is correctly rounded to nearest)."""
    d = float(v)
    return math.nextafter(d, -math.inf) if Fraction(d) > v else d


def round_up(v: Fraction) -> float:
    """Returns the smallest double >= v."""
    d = float(v)
    return math.nextafter(d, math.inf) if Fraction(d) < v else d
