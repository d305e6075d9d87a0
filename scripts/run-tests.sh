#!/usr/bin/env bash
# Installs dependencies, builds from scratch with warnings as errors, and runs the test suite
# (C++ tests, the Python tests through ctest, then the install-and-consume check).
# Environment: ALHAZEN_TEST_SEED (random seed), ALHAZEN_TEST_MULTIPLIER (iteration multiplier).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset ci --fresh >/dev/null
cmake --build --preset ci
ctest --preset ci
# The Python tests (tests/python) ran inside ctest (labels python.*).  Then the
# installed library: consumers via find_package and pkg-config, static and shared.
bash tests/consumer/run.sh build/ci --shared
