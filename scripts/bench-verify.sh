#!/usr/bin/env bash
# Times generate, verify --check-manifest and verify --implementation fast on one generated
# dataset (docs/datasets.md, "Throughput of verify"), for one binary or two side by side in
# one run (a build before a change, and after):
#   bash scripts/bench-verify.sh NEW/alhazen [OLD/alhazen] [RECORDS]   (default 10^6 records)
# Each binary generates its own dataset (same options: the same records; OLD's manifest may be
# an older version, checked by OLD) in a mktemp directory, removed at the end. Every command is
# run REPS times (default 3, env REPS); the table gives the median wall time, the CPU time
# (user+sys) of that run, records/s by wall time and by CPU time, and the speedups of NEW over
# OLD (OLD's time / NEW's time) by wall and by CPU time.
# On a shared machine wall times depend on the other jobs: compare within one run, and read
# the CPU columns (records per CPU second) as the machine-independent figure.
set -euo pipefail
new=$(realpath "$1")
old=${2:+$(realpath "$2")}
n=${3:-1000000}
reps=${REPS:-3}
dir=$(mktemp -d "${TMPDIR:-/tmp}/alhazen_bench_verify.XXXXXX")
trap 'rm -rf "$dir"' EXIT

# run LABEL CMD...: REPS runs; prints "LABEL wall cpu" of the median-wall run.
run() {
  local label=$1; shift
  local rows=()
  for ((i = 0; i < reps; i++)); do
    /usr/bin/time -f '%e %U %S' -o "$dir/time" "$@" > /dev/null 2> "$dir/err" || {
      [[ $? -le 1 ]] || { cat "$dir/err" >&2; exit 1; }
    }
    read -r w u s < <(tail -1 "$dir/time")
    rows+=("$w $(echo "$u + $s" | bc)")
  done
  printf '%s\n' "${rows[@]}" | sort -n | sed -n "$(( (reps + 1) / 2 ))p" | sed "s/^/$label /"
}

bins=(new)
[[ -n "$old" ]] && bins=(old new)
results=()
for b in "${bins[@]}"; do
  bin=$new; [[ $b == old ]] && bin=$old
  results+=("$(run "$b:generate" "$bin" generate --families generic_mid --count "$n" --seed 7 --threads 2 \
               --no-progress --output "$dir/$b.jsonl")")
  results+=("$(run "$b:check-manifest" "$bin" verify --check-manifest "$dir/$b.jsonl.manifest.json")")
  for t in 1 2; do
    results+=("$(run "$b:verify-fast-${t}t" "$bin" verify "$dir/$b.jsonl" --implementation fast --threads $t --quiet)")
  done
done
bytes=$(stat -c %s "$dir/new.jsonl")
echo "records: $n, data file: $bytes bytes, $reps runs each (median wall), $(nproc) cores, load: $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-26s %9s %9s %14s %14s %10s %10s\n' command wall_s cpu_s rec/s_wall rec/s_cpu speedup_w speedup_c
for r in "${results[@]}"; do
  read -r label w c <<< "$r"
  name=${label#*:}
  rw="" rc=""
  if [[ $label == new:* && -n "$old" ]]; then
    for o in "${results[@]}"; do
      read -r ol ow oc <<< "$o"
      if [[ $ol == "old:$name" ]]; then
        rw=$(echo "scale=2; $ow / $w" | bc)
        rc=$(echo "scale=2; $oc / $c" | bc)
      fi
    done
  fi
  printf '%-26s %9s %9s %14.0f %14.0f %10s %10s\n' "$label" "$w" "$c" "$(echo "$n / $w" | bc -l)" \
    "$(echo "$n / $c" | bc -l)" "$rw" "$rc"
done
