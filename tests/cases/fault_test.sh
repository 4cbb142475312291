#!/usr/bin/env bash
# Faults injected into a running `fdem` (docs/reliability.md "Faults injected"):
#   sigterm  SIGTERM mid-run: exit 130 and a checkpoint; --restart from it ends with the
#            output of the uninterrupted run, every dataset bit for bit
#   sigkill  SIGKILL mid-run: run.h5 still opens, holds every series row and snapshot the
#            run wrote before the last, and --restart from the last checkpoint ends with the
#            uninterrupted run's output
#   fsize    a file-size limit (ulimit -f, SIGXFSZ ignored so write() fails with EFBIG) as a
#            full disk: exit 2, a message naming the file (run.h5, or the checkpoint being
#            written) and "File too large", and what run.h5 held before the limit reads back
# Any kind of run with checkpoints: DEM, explicit or static FE, surface-coupled.
# usage: fault_test.sh FDEM CASE.json MODE [LIMIT_KIB]   (CASE.json has output.checkpoint_every;
#        LIMIT_KIB: the file-size limit of fsize, default 400)
set -u
fdem="$1"; case_file="$2"; mode="$3"; limit="${4:-400}"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
py=/usr/bin/python3

# Compares every dataset of two run files, bit for bit.
same() {
  "$py" - "$1" "$2" <<'PY'
import sys, h5py, numpy as np
a, b = (h5py.File(p, "r") for p in sys.argv[1:3])
names = []
a.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
other = []
b.visititems(lambda n, o: other.append(n) if isinstance(o, h5py.Dataset) else None)
assert sorted(names) == sorted(other), set(names) ^ set(other)
for n in names:
    x, y = a[n][()], b[n][()]
    assert x.shape == y.shape and x.tobytes() == y.tobytes(), n
print(len(names), "datasets identical")
PY
}

# Starts a run in the background and waits until it has written its first checkpoint (of
# about 34: the signal then comes early in the run however fast the machine is).
start_and_wait() {
  "$fdem" run "$case_file" --out "$dir/b" --quiet 2>"$dir/b.err" &
  pid=$!
  for _ in $(seq 1 1200); do
    [ -e "$dir/b/checkpoint.h5" ] && break
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.02
  done
  sleep 0.05
}

case "$mode" in
  sigterm | sigkill)
    "$fdem" run "$case_file" --out "$dir/a" --quiet 2>/dev/null || { echo "reference run failed"; exit 1; }
    start_and_wait
    if [ "$mode" = sigterm ]; then
      kill -s TERM "$pid"
      wait "$pid"; code=$?
      [ "$code" -eq 130 ] || { echo "expected exit code 130 after SIGTERM, got $code"; cat "$dir/b.err"; exit 1; }
      grep -q -- "--restart" "$dir/b.err" || { echo "no restart hint:"; cat "$dir/b.err"; exit 1; }
    else
      kill -s KILL "$pid"
      wait "$pid"; code=$?
      [ "$code" -eq 137 ] || { echo "expected exit code 137 after SIGKILL, got $code"; exit 1; }
      # The killed file opens, every dataset reads and every series has whole rows.
      "$py" - "$dir/b/run.h5" <<'PY' || exit 1
import sys, h5py
f = h5py.File(sys.argv[1], "r")
n = [0]
def read(name, o):
    if isinstance(o, h5py.Dataset):
        o[()]
        n[0] += 1
f.visititems(read)
rows = len(f["series/time"])
# DEM rows are written together; FE runs write dt and dt_critical once
odd = {k: len(v) for k, v in f["series"].items() if len(v) not in (1, rows)}
assert rows >= 2 and not odd, (rows, odd)
outputs = [g for g in ("particles", "fields", "snapshots") if g in f]
print("killed run readable:", n[0], "datasets,", rows, "series rows,",
      {g: len(f[g]) for g in outputs})
PY
    fi
    [ -e "$dir/b/checkpoint.h5" ] || { echo "no checkpoint written"; exit 1; }
    "$fdem" run "$case_file" --out "$dir/b" --restart "$dir/b/checkpoint.h5" --quiet 2>"$dir/r.err" ||
      { echo "restart failed:"; cat "$dir/r.err"; exit 1; }
    same "$dir/a/run.h5" "$dir/b/run.h5" || exit 1
    ;;
  fsize)
    mkdir -p "$dir/b"
    (trap '' XFSZ; ulimit -f "$limit"; exec "$fdem" run "$case_file" --out "$dir/b" --quiet) 2>"$dir/b.err"
    code=$?
    [ "$code" -eq 2 ] || { echo "expected exit code 2 at the file-size limit, got $code"; cat "$dir/b.err"; exit 1; }
    grep -Eq "(run|checkpoint)\.h5" "$dir/b.err" && grep -q "File too large" "$dir/b.err" ||
      { echo "message lacks the file or the reason:"; cat "$dir/b.err"; exit 1; }
    "$py" - "$dir/b/run.h5" <<'PY' || exit 1
import sys, h5py
f = h5py.File(sys.argv[1], "r")
n = len(f["series/time"][()])
assert n >= 2, n
outputs = [g for g in ("particles", "fields", "snapshots") if g in f]
for g in outputs:
    for k in f[g]:
        f[g][k].visititems(lambda name, o: o[()] if isinstance(o, h5py.Dataset) else None)
print("run.h5 at the size limit readable:", n, "series rows,", {g: len(f[g]) for g in outputs})
PY
    ;;
  *) echo "unknown mode $mode"; exit 1 ;;
esac
