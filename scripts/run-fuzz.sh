#!/usr/bin/env bash
# Usage: scripts/run-fuzz.sh [SECONDS] [--long] [--only T1,T2,...] [--preset fuzz|fuzz-volume]
# Builds a fuzz preset (default `fuzz`: clang++, libFuzzer + ASan + UBSan; `fuzz-volume`: libFuzzer
# + UBSan without ASan, for long runs: docs/hardening.md, "Fuzzing") and runs every fuzz target, or
# only the targets named by --only (comma-separated, e.g. fuzz_fast_certified_volume), one after
# the other, for SECONDS (the argument, else FUZZ_SECONDS, default 60) seconds each, starting from
# its seed corpus in tests/fuzz/corpus/<target>/
# (new inputs go to a scratch corpus under build/<preset>/work/, never into the repository).
# Prints, per target, the executions, the executions per second (libFuzzer's, per second of wall
# time) and per CPU second (the target's user + system time: the honest figure on a shared
# machine), and the totals; exits non-zero when a target finds a crash, a leak, a timeout
# (> FUZZ_UNIT_TIMEOUT s, default 60) or an oracle failure (the reproducer is written to
# build/<preset>/artifacts/).
# A target may cap its own time: tests/fuzz/<target>.max_seconds holds the most seconds it runs
# (min with SECONDS), so CI time stays bounded as targets are added; with --long the caps are
# ignored and every target runs SECONDS (a long run, e.g.
# `scripts/run-fuzz.sh 1200 --long --only fuzz_fast_certified_volume --preset fuzz-volume`).
# Fresh Debian machine: scripts/install-deps.sh --fuzz   (clang, libclang-rt-14-dev)
set -euo pipefail
cd "$(dirname "$0")/.."
usage="usage: run-fuzz.sh [SECONDS] [--long] [--only T1,T2,...] [--preset fuzz|fuzz-volume]"
secs="${FUZZ_SECONDS:-60}"
long=0
only=""
preset=fuzz
while (($# > 0)); do
  case "$1" in
    --long) long=1 ;;
    --only) (($# >= 2)) || { echo "run-fuzz.sh: --only needs a list of targets; $usage" >&2; exit 2; }
            only="$2"; shift ;;
    --only=*) only="${1#--only=}" ;;
    --preset) (($# >= 2)) || { echo "run-fuzz.sh: --preset needs a name; $usage" >&2; exit 2; }
              preset="$2"; shift ;;
    --preset=*) preset="${1#--preset=}" ;;
    ''|*[!0-9]*) echo "run-fuzz.sh: $usage (got '$1')" >&2; exit 2 ;;
    *) secs="$1" ;;
  esac
  shift
done
case "$preset" in
  fuzz|fuzz-volume) ;;
  *) echo "run-fuzz.sh: unknown preset '$preset' (fuzz or fuzz-volume)" >&2; exit 2 ;;
esac
targets=()
if [[ -n "$only" ]]; then
  IFS=',' read -r -a targets <<< "$only"
  for t in "${targets[@]}"; do
    if [[ ! "$t" =~ ^fuzz_[a-z0-9_]+$ || ! -f "tests/fuzz/$t.cpp" ]]; then
      echo "run-fuzz.sh: no fuzz target '$t' (tests/fuzz/fuzz_*.cpp)" >&2
      exit 2
    fi
  done
else
  for src in tests/fuzz/fuzz_*.cpp; do targets+=("$(basename "$src" .cpp)"); done
fi
unit_timeout="${FUZZ_UNIT_TIMEOUT:-60}"
cmake --preset "$preset" >/dev/null
if [[ -n "$only" ]]; then
  cmake --build --preset "$preset" --target "${targets[@]}"
else
  cmake --build --preset "$preset" --target alhazen_fuzzers
fi
dir="build/$preset"
mkdir -p "$dir/artifacts"
# Sets cpu_s to the CPU seconds (user + system) of this shell's finished children: the `times`
# builtin run in this shell (in a command substitution it would report a subshell's children).
times_file="$dir/.times"
cpu_now() {
  times > "$times_file"
  cpu_s=$(awk 'NR == 2 {
    n = split($0, f, " "); s = 0
    for (i = 1; i <= n; ++i) { split(f[i], p, "m"); sub("s", "", p[2]); s += p[1] * 60 + p[2] }
    printf "%.2f", s }' "$times_file")
}
status=0
summary=""
total_execs=0
total_wall=0
total_cpu=0
for t in "${targets[@]}"; do
  bin=$(find "$dir" -type f -name "$t" -perm -u+x | head -1)
  work="$dir/work/$t"
  mkdir -p "$work"
  log="$dir/$t.log"
  t_secs="$secs"
  if ((long == 0)) && [[ -f "tests/fuzz/$t.max_seconds" ]]; then
    cap=$(tr -dc 0-9 < "tests/fuzz/$t.max_seconds")
    if [[ -n "$cap" ]] && ((cap < t_secs)); then t_secs="$cap"; fi
  fi
  echo "== $t: ${t_secs} s ($preset)"
  cpu_now
  cpu0="$cpu_s"
  wall0=$(date +%s.%N)
  set +e
  "$bin" -max_total_time="$t_secs" -timeout="$unit_timeout" -rss_limit_mb=4096 -print_final_stats=1 \
    -artifact_prefix="$dir/artifacts/$t-" "$work" "tests/fuzz/corpus/$t" >"$log" 2>&1
  rc=$?
  set -e
  wall=$(awk -v a="$wall0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
  cpu_now
  cpu=$(awk -v a="$cpu0" -v b="$cpu_s" 'BEGIN { printf "%.2f", b - a }')
  execs=$(grep -a -m1 '^stat::number_of_executed_units:' "$log" | awk '{print $2}')
  rate=$(grep -a -m1 '^stat::average_exec_per_sec:' "$log" | awk '{print $2}')
  per_cpu=$(awk -v n="${execs:-0}" -v c="$cpu" 'BEGIN { if (c > 0) printf "%.0f", n / c; else print "?" }')
  line="$t: ${execs:-?} executions, ${rate:-?} exec/s, ${per_cpu} exec per CPU s (${cpu} CPU s in ${wall} s), exit $rc"
  echo "$line"
  summary+="$line"$'\n'
  total_execs=$((total_execs + ${execs:-0}))
  total_wall=$(awk -v a="$total_wall" -v b="$wall" 'BEGIN { printf "%.2f", a + b }')
  total_cpu=$(awk -v a="$total_cpu" -v b="$cpu" 'BEGIN { printf "%.2f", a + b }')
  if ((rc != 0)); then
    status=1
    grep -a -E 'ERROR|oracle failed|SUMMARY|Test unit written' "$log" | head -20 || true
  fi
done
echo "run-fuzz summary ($preset):"
printf '%s' "$summary"
awk -v n="$total_execs" -v w="$total_wall" -v c="$total_cpu" 'BEGIN {
  printf "total: %d executions in %.0f s (%.0f exec/s), %.0f CPU s (%.0f exec per CPU s)\n",
         n, w, (w > 0 ? n / w : 0), c, (c > 0 ? n / c : 0) }'
exit $status
