#!/usr/bin/env bash
# Installs dependencies, builds from scratch with warnings as errors, and runs the test suite
# (C++ tests, the Python tests through ctest, then the install-and-consume check).
# Environment: ALHAZEN_TEST_SEED (random seed), ALHAZEN_TEST_MULTIPLIER (iteration multiplier).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
# ccache (installed by install-deps.sh) compiles each object once: the consumer check's shared
# build below then reuses the library objects of this build (same compile lines). The build
# tree itself is configured from scratch (--fresh) either way.
if [[ -z "${CMAKE_CXX_COMPILER_LAUNCHER:-}" ]] && command -v ccache >/dev/null; then
  export CMAKE_CXX_COMPILER_LAUNCHER=ccache
fi
start=$(date +%s)
cmake --preset ci --fresh >/dev/null
cmake --build --preset ci
echo "run-tests: build done in $(( $(date +%s) - start )) s"
ctest --preset ci
echo "run-tests: ctest done in $(( $(date +%s) - start )) s"
# The Python tests (tests/python) ran inside ctest (labels python.*).  Then the
# installed library: consumers via find_package and pkg-config, static and shared.
bash tests/consumer/run.sh build/ci --shared
echo "run-tests: consumers done in $(( $(date +%s) - start )) s"
