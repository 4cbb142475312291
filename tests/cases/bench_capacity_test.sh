#!/usr/bin/env bash
# `fdem bench dem --capacity` (cases/bench_capacity.cpp): starts two 1-thread copies and one
# 2-thread run of the benchmark as child processes and prints the copies' rates, their sum
# and the efficiency; a bad --threads is refused with exit code 1. Timings are not checked
# (a test is no benchmark): only that every figure is there, positive, and consistent.
set -euo pipefail
fdem="$1"
err="$(mktemp)"
trap 'rm -f "$err"' EXIT
out="$("$fdem" bench dem --capacity --steps 20 --warmup 0)"
echo "$out"
get() { sed -n "s/^$1=//p" <<<"$out"; }
for k in copy1_particle_steps_per_s copy2_particle_steps_per_s capacity_particle_steps_per_s \
         threads_2_particle_steps_per_s efficiency_particle_steps_per_s; do
  v="$(get "$k")"
  [[ -n "$v" ]] || { echo "missing $k"; exit 1; }
  awk -v v="$v" 'BEGIN { exit !(v > 0) }' || { echo "$k=$v is not positive"; exit 1; }
done
# capacity = copy1 + copy2 (to the 4 printed digits), efficiency = 2-thread / capacity
awk -v a="$(get copy1_particle_steps_per_s)" -v b="$(get copy2_particle_steps_per_s)" \
    -v c="$(get capacity_particle_steps_per_s)" -v t="$(get threads_2_particle_steps_per_s)" \
    -v e="$(get efficiency_particle_steps_per_s)" \
    'BEGIN { exit !(sqrt(((a + b) / c - 1) ^ 2) < 2e-3 && sqrt((t / c / e - 1) ^ 2) < 2e-2) }' ||
  { echo "capacity or efficiency inconsistent"; exit 1; }
set +e
"$fdem" bench dem --capacity --threads 1 >/dev/null 2>"$err"
rc=$?
set -e
[[ $rc -eq 1 ]] || { echo "--capacity --threads 1: exit code $rc, expected 1"; exit 1; }
grep -q -- "--threads must be in \[2, 64\]" "$err" || { cat "$err"; exit 1; }
echo "bench --capacity: ok"
