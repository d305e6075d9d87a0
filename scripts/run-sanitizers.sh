#!/usr/bin/env bash
# Builds the `asan` preset (AddressSanitizer + UndefinedBehaviorSanitizer, RelWithDebInfo,
# -fno-sanitize-recover=all so any UB finding fails the test) and runs the test suite under it.
# Optionally also the `tsan` preset on the thread-safety test.
#
# Usage: scripts/run-sanitizers.sh [--subset] [--tsan]
#   (default)  the whole test suite under ASan+UBSan
#   --subset   the documented subset (docs/hardening.md, "Sanitizers"): the hardening, formats,
#              cli and paths groups
# ALHAZEN_TEST_MULTIPLIER defaults to 0.25 here (a quarter of the randomized volume), set it to override.
#   --tsan     also build the `tsan` preset and run hardening.test_threads under ThreadSanitizer
# Fresh Debian machine: run scripts/install-deps.sh first (gcc's libasan/libubsan/libtsan come with g++).
set -euo pipefail
cd "$(dirname "$0")/.."
subset=0
tsan=0
for a in "$@"; do
  case "$a" in
    --subset) subset=1 ;;
    --tsan) tsan=1 ;;
    *) echo "usage: $0 [--subset] [--tsan]" >&2; exit 2 ;;
  esac
done
# The sanitized CLI runs several times slower: scale the hang detectors of the hardening tests.
export ALHAZEN_TEST_TIMEOUT_SCALE="${ALHAZEN_TEST_TIMEOUT_SCALE:-8}"
# A quarter of the randomized volume (every test case and code path still runs; the plain build
# runs the full volume): ASan+UBSan code is ~10x slower and CI has 30 minutes in all.
export ALHAZEN_TEST_MULTIPLIER="${ALHAZEN_TEST_MULTIPLIER:-0.25}"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
start=$(date +%s)
cmake --preset asan >/dev/null
cmake --build --preset asan
if ((subset)); then
  ctest --preset asan -L 'hardening|formats|cli|paths'
else
  ctest --preset asan
fi
echo "run-sanitizers: asan+ubsan suite finished in $(( $(date +%s) - start )) s"
if ((tsan)); then
  export TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}"
  cmake --preset tsan >/dev/null
  cmake --build --preset tsan --target hardening_test_threads
  ctest --preset tsan -R '^hardening\.test_threads$'
  echo "run-sanitizers: tsan finished in $(( $(date +%s) - start )) s"
fi
