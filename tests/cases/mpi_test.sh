#!/usr/bin/env bash
# FE² over MPI ranks (docs/user_guide.md "Running on several MPI ranks"), on this machine's
# loopback only (tests/cases/CMakeLists.txt sets the OpenMPI environment):
#   bits      1 rank (no mpirun), 2 ranks x 1 thread and 2 ranks x 2 threads: run.h5 and
#             rve.h5 identical, every dataset bit for bit (but wall_time)
#   restart   a checkpoint of a 2-rank run continued on 1 rank, and one of a 1-rank run
#             continued on 2 ranks, end with the uninterrupted run's output, bit for bit
#   failure   RVEs that cannot reach equilibrium (on both ranks): every rank stops (no
#             hang: a time limit), exit code 2, the message names a Gauss point of rank 1,
#             run.h5 says "failed" and checkpoint_last.h5 holds the last converged state
#   refuse    a DEM run and `fdem bench dem` on 2 ranks: exit 1 with a clear message
# usage: mpi_test.sh FDEM CASE.json MODE MPI(ON|OFF)   (exit 77: skipped, built without MPI)
set -u
fdem="$1"; case_file="$2"; mode="$3"; with_mpi="$4"
case "$with_mpi" in ON | on | TRUE | true | 1) ;; *) echo "built without FDEM_MPI: skipped"; exit 77 ;; esac
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
py=/usr/bin/python3
mpi() { timeout 120 mpirun -np "$1" --oversubscribe --bind-to none "${@:2}"; }

# Every dataset of two output files, bit for bit (wall_time aside).
same() {
  "$py" - "$1" "$2" <<'PY'
import sys, h5py
a, b = (h5py.File(p, "r") for p in sys.argv[1:3])
def names(f):
    out = []
    f.visititems(lambda n, o: out.append(n) if isinstance(o, h5py.Dataset) else None)
    return sorted(n for n in out if "wall_time" not in n)
na, nb = names(a), names(b)
assert na == nb, set(na) ^ set(nb)
for n in na:
    x, y = a[n][()], b[n][()]
    assert x.shape == y.shape and x.tobytes() == y.tobytes(), n
print(sys.argv[1], "=", sys.argv[2] + ":", len(na), "datasets identical")
PY
}
same_run() { same "$1/run.h5" "$2/run.h5" && same "$1/rve.h5" "$2/rve.h5"; }

# A folder with the prepared RVEs of folder $1 (each run would prepare them again).
with_rves() { mkdir -p "$2"; cp "$1"/rve_prepared_*.h5 "$2"/; }

case "$mode" in
  bits)
    "$fdem" run "$case_file" --out "$dir/one" --quiet 2>"$dir/one.err" || { cat "$dir/one.err"; exit 1; }
    with_rves "$dir/one" "$dir/two"
    mpi 2 "$fdem" run "$case_file" --out "$dir/two" --quiet 2>"$dir/two.err" || { cat "$dir/two.err"; exit 1; }
    same_run "$dir/one" "$dir/two" || exit 1
    with_rves "$dir/one" "$dir/two_t2"
    mpi 2 "$fdem" run "$case_file" --out "$dir/two_t2" --threads 2 2>"$dir/t2.err" || { cat "$dir/t2.err"; exit 1; }
    same_run "$dir/one" "$dir/two_t2" || exit 1
    grep -q "2 MPI ranks" "$dir/t2.err" || { echo "no rank count in the log:"; cat "$dir/t2.err"; exit 1; }
    grep -Eq "\(([1-9][0-9]*) RVE moves\)" "$dir/t2.err" || { echo "no RVE moved between ranks:"; cat "$dir/t2.err"; exit 1; }
    ;;
  restart)
    "$fdem" run "$case_file" --out "$dir/one" --quiet 2>/dev/null || { echo "reference run failed"; exit 1; }
    with_rves "$dir/one" "$dir/two"
    mpi 2 "$fdem" run "$case_file" --out "$dir/two" --quiet 2>"$dir/two.err" || { cat "$dir/two.err"; exit 1; }
    # 2 ranks -> 1 rank, from step 2 of 4
    with_rves "$dir/one" "$dir/r1"
    "$fdem" run "$case_file" --out "$dir/r1" --restart "$dir/two/checkpoint_2.h5" --quiet 2>"$dir/r1.err" ||
      { cat "$dir/r1.err"; exit 1; }
    same "$dir/one/run.h5" "$dir/r1/run.h5" >/dev/null 2>&1 && { echo "a restart should hold the steps from 2 on only"; exit 1; }
    "$py" - "$dir/one/run.h5" "$dir/r1/run.h5" "$dir/one/checkpoint_last.h5" "$dir/r1/checkpoint_last.h5" <<'PY' || exit 1
import sys, h5py
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
# the restarted run's series (but its first row, its start) are the last rows of the
# uninterrupted run's (the counters of RVE solves start again at a restart)
for n in b["series"]:
    if n in ("wall_time", "rve_solves", "rve_dem_steps", "rve_predictions"): continue
    x, y = a["series"][n][()], b["series"][n][()][1:]
    assert len(y) == 2 and x[len(x) - len(y):].tobytes() == y.tobytes(), n
ca, cb = h5py.File(sys.argv[3], "r"), h5py.File(sys.argv[4], "r")
names = []
ca.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
for n in names:
    assert ca[n][()].tobytes() == cb[n][()].tobytes(), n
print("2 ranks -> 1 rank: series and final checkpoint identical,", len(names), "datasets")
PY
    # 1 rank -> 2 ranks
    with_rves "$dir/one" "$dir/r2"
    mpi 2 "$fdem" run "$case_file" --out "$dir/r2" --restart "$dir/one/checkpoint_2.h5" --quiet 2>"$dir/r2.err" ||
      { cat "$dir/r2.err"; exit 1; }
    same "$dir/r1/run.h5" "$dir/r2/run.h5" && same "$dir/r1/checkpoint_last.h5" "$dir/r2/checkpoint_last.h5" || exit 1
    ;;
  failure)
    "$py" - "$case_file" "$dir/bad.json" <<'PY'
import sys, re, json
text = re.sub(r"^\s*//.*$", "", open(sys.argv[1]).read(), flags=re.M)
j = json.loads(text)
j["rve"]["solve"] = {"tol_unbalanced": 1e-12, "max_relax_steps": 20, "check_interval": 10}
json.dump(j, open(sys.argv[2], "w"), indent=1)
PY
    mpi 2 "$fdem" run "$dir/bad.json" --out "$dir/bad" 2>"$dir/bad.err"; code=$?
    [ "$code" -eq 124 ] && { echo "the failing run hung (killed after 120 s)"; exit 1; }
    [ "$code" -eq 2 ] || { echo "expected exit code 2, got $code"; cat "$dir/bad.err"; exit 1; }
    grep -q "RVE at element 1, Gauss point 0 did not reach equilibrium" "$dir/bad.err" ||
      { echo "rank 1's Gauss point not named:"; cat "$dir/bad.err"; exit 1; }
    [ "$(grep -c "run failed" "$dir/bad.err")" -eq 1 ] || { echo "not one message:"; cat "$dir/bad.err"; exit 1; }
    "$py" - "$dir/bad" <<'PY' || exit 1
import sys, h5py
d = sys.argv[1]
f = h5py.File(d + "/run.h5", "r")
s = f["meta"].attrs["status"]
assert (s.decode() if isinstance(s, bytes) else s) == "failed", s
c = h5py.File(d + "/checkpoint_last.h5", "r")
off = c["checkpoint/rve/particle_offset"][()]
assert len(off) == 9 and all(off[1:] - off[:-1] == 64), off  # every RVE, from both ranks
assert c["checkpoint"].attrs["t"] == 0.0
print("failed run: status failed, checkpoint_last.h5 with all", len(off) - 1, "RVEs at t = 0")
PY
    ;;
  refuse)
    dem_case=$(dirname "$case_file")/../../cases/dem_settle/case.json
    mpi 2 "$fdem" run "$dem_case" --out "$dir/dem" 2>"$dir/dem.err"; code=$?
    [ "$code" -eq 1 ] || { echo "a DEM run on 2 ranks: expected exit code 1, got $code"; cat "$dir/dem.err"; exit 1; }
    grep -q "only FE2 runs" "$dir/dem.err" || { echo "unclear message:"; cat "$dir/dem.err"; exit 1; }
    [ -e "$dir/dem/run.h5" ] && { echo "the refused run wrote output"; exit 1; }
    mpi 2 "$fdem" bench dem 2>"$dir/bench.err"; code=$?
    [ "$code" -eq 1 ] && grep -q "one MPI rank" "$dir/bench.err" ||
      { echo "fdem bench dem on 2 ranks: expected exit 1 and a message, got $code"; cat "$dir/bench.err"; exit 1; }
    ;;
  *) echo "unknown mode $mode"; exit 1 ;;
esac
echo "mpi $mode: passed"
