#!/usr/bin/env bash
# First README command: set up, build, run the default case and plot it.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/setup.sh"
out="$root/results/dem_settle"
"$root/build/cases/fdem" run "$root/cases/dem_settle/case.json" --out "$out" --threads "$(nproc)"
/usr/bin/python3 "$root/scripts/plot_series.py" "$out/run.h5" --out "$out"
echo "results and plots are in $out"
