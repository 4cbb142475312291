#!/usr/bin/env bash
# Smoke test of scripts/fe2_plots.py, the pictures the FE² READMEs are made with: run the
# reduced hollow cylinder (cases/fe2_hollow_cylinder/case_reduced.json, ~12 s) and draw
# every picture of the case README from it; each command must succeed and write its PNG.
# Then a restart of it (--then).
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
# A run restarted from an intermediate checkpoint (its own folder): --then numbers its
# outputs as those of one run; restarts are bit-for-bit, so output K of the pair must be
# the first run's output K (time and strain).
"$fdem" run "$src/cases/fe2_hollow_cylinder/case_reduced.json" --out "$work/cont" --threads 1 --quiet \
  --restart "$work/run/checkpoint_10.h5"
run invariant "$work/run" --then "$work/cont" --output 5 10 20 --points && expect fe2_strain_invariant_points.png
run inner "$work/run" --then "$work/cont" --output 5 20 && expect fe2_inner_wall.png
run response "$work/run" --then "$work/cont" --output 5 20 && expect fe2_response.png
PYTHONPATH="$src/scripts" "$py" - "$work/run" "$work/cont" <<'PY'
import sys, types, h5py, numpy as np
import fe2_plots
runs = fe2_plots._Outputs(types.SimpleNamespace(dir=sys.argv[1], then=[sys.argv[2]]))
with h5py.File(sys.argv[1] + "/run.h5", "r") as f:
    n = len(f["/fields"])
    assert len(runs.keys()) == n, (len(runs.keys()), n)
    for k in (0, 9, 10, 11, n - 1):
        assert runs.time(k) == f[f"/fields/{k}"].attrs["time"], k
        assert np.array_equal(runs.read(k, "strain"), f[f"/fields/{k}/strain"][...]), k
    assert runs.src[11][0].startswith(sys.argv[2]) and runs.src[9][0].startswith(sys.argv[1])
print("--then numbering: output K of run + restart equals output K of the run")
PY
echo "all pictures written"
