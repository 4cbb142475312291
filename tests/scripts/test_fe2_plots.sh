#!/usr/bin/env bash
# Smoke test of scripts/fe2_plots.py, the pictures the FE² READMEs are made with: run the
# reduced hollow cylinder (cases/fe2_hollow_cylinder/case_reduced.json, ~12 s) and draw
# every picture of the case README from it; each command must succeed and write its PNG.
# Usage: test_fe2_plots.sh FDEM SOURCE_DIR WORK_DIR
set -euo pipefail
fdem=$1 src=$2 work=$3
py=/usr/bin/python3  # Debian's python3-h5py/numpy/matplotlib (README, set-up)
rm -rf "$work" && mkdir -p "$work/pictures"
"$fdem" run "$src/cases/fe2_hollow_cylinder/case_reduced.json" --out "$work/run" --threads 1 --quiet
plots="$src/scripts/fe2_plots.py"
expect() {  # expect FILE: the picture exists and is a PNG
  [ -s "$work/pictures/$1" ] || { echo "FAIL: $1 not written"; exit 1; }
  head -c 8 "$work/pictures/$1" | od -An -c | grep -q 'P   N   G' || { echo "FAIL: $1 is not a PNG"; exit 1; }
  rm "$work/pictures/$1"
}
run() { echo "+ fe2_plots.py $*"; "$py" "$plots" "$@" --out "$work/pictures"; }
run invariant "$work/run" --output 0 5 && expect fe2_strain_invariant.png
run invariant "$work/run" --output 0 5 --zoom 14 --points --vmax 0.03 && expect fe2_strain_invariant_points.png
run invariant "$work/run" --zoom 14 --points --vmax 0.03 --unwrap --spirals 34 && expect fe2_strain_invariant_points_unwrapped.png
run invariant "$work/run" --spirals 34 && expect fe2_strain_invariant.png
run inner "$work/run" && expect fe2_inner_wall.png
run response "$work/run" && expect fe2_response.png
run chains "$work/run" --point 0 --output 5 && expect fe2_chains_gp0_out5.png
run chains "$work/run" --checkpoint "$work/run/checkpoint_last.h5" --point band && expect fe2_chains_band.png
run chains "$work/run" --checkpoint "$work/run/checkpoint_last.h5" --point far && expect fe2_chains_far.png
echo "all pictures written"
