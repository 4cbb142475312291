#!/usr/bin/env bash
# fdem against LAMMPS on the settled-bed benchmark (cases/bench_data/README.md), side by
# side: for each row (disks x cores) the two codes run alternately, three times each, and
# the medians and their ratio are printed as a markdown table. One core is 1 thread
# (fdem) or 1 MPI rank (LAMMPS); two cores are 2 OpenMP threads or 2 MPI ranks. For the
# 2-core rows the machine's capacity is printed too: two 1-thread fdem runs at the same
# time, throughputs added (a 2-vCPU virtual machine may not give two cores' worth).
#
# usage: scripts/bench_vs_lammps.sh [--repeats N] [--rows "10000:1 100000:1 10000:2 100000:2"]
# Installs LAMMPS and OpenMPI (Debian packages lammps, openmpi-bin) if they are missing, and
# builds fdem (scripts/setup.sh) if build/cases/fdem does not exist.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
repeats=3
rows="10000:1 100000:1 10000:2 100000:2"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --repeats) repeats="$2"; shift 2 ;;
    --rows) rows="$2"; shift 2 ;;
    -h|--help) sed -n 2,12p "$0"; exit 0 ;;
    *) echo "bench_vs_lammps: unknown option $1 (allowed: --repeats N, --rows LIST)" >&2; exit 1 ;;
  esac
done
[[ "$repeats" =~ ^[1-9][0-9]*$ ]] || { echo "bench_vs_lammps: --repeats must be a positive integer" >&2; exit 1; }

sudo_if_needed() { if [[ $(id -u) -eq 0 ]]; then "$@"; else sudo "$@"; fi; }
if ! command -v lmp >/dev/null || ! command -v mpirun >/dev/null; then
  echo "bench_vs_lammps: installing lammps and openmpi-bin" >&2
  sudo_if_needed apt-get update -qq
  sudo_if_needed env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq lammps openmpi-bin >&2
fi
fdem="$root/build/cases/fdem"
[[ -x "$fdem" ]] || "$root/scripts/setup.sh" >&2

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 "$root/cases/bench_data/lammps/xyr_to_lammps_data.py" \
  "$root/cases/bench_data/dem_bed_settled_10k.xyr" "$work/settled_10k.data"
cp "$root/cases/bench_data/lammps/dem_bed.in" "$work/"

timed_steps() { [[ "$1" -ge 100000 ]] && echo 3000 || echo 10000; }

# particle-steps/s of one LAMMPS run: atoms x steps / time of the last (timed) loop.
lammps_run() {
  local disks=$1 cores=$2 rep=$(( $1 / 10000 )) log
  log="$work/lammps.log"
  (cd "$work" && if [[ $cores -eq 1 ]]; then
      lmp -in dem_bed.in -var rep "$rep" -var nsteps "$(timed_steps "$disks")" -log none -screen "$log" >/dev/null
    else
      mpirun --allow-run-as-root --oversubscribe -np "$cores" lmp -in dem_bed.in -var rep "$rep" \
        -var nsteps "$(timed_steps "$disks")" -log none -screen "$log" >/dev/null
    fi)
  grep "^Loop time of" "$log" | tail -1 |
    awk '{printf "%.4g\n", $(NF-1) * $(NF-4) / $4}'
}

# particle-steps/s of one fdem run.
fdem_run() {
  "$fdem" bench dem --particles "$1" --threads "$2" --no-thread-check |
    sed -n 's/^particle_steps_per_s=//p'
}

# Two 1-thread fdem runs at the same time, throughputs added.
fdem_capacity() {
  local a="$work/cap_a" b="$work/cap_b"
  fdem_run "$1" 1 >"$a" &
  fdem_run "$1" 1 >"$b" &
  wait
  awk '{s += $1} END {printf "%.4g\n", s}' "$a" "$b"
}

median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }

lammps_version=$(lmp -h | sed -n 's/^Large-scale Atomic\/Molecular Massively Parallel Simulator - //p' | head -1)
echo "fdem $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo '?') against LAMMPS $lammps_version, $(nproc) vCPUs, $(date -u +%Y-%m-%d), medians of $repeats runs, particle-steps/s"
echo
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "| disks | cores | LAMMPS | fdem | fdem / LAMMPS | fdem capacity (2 x 1 thread) | fdem / capacity |"
echo "|---|---|---|---|---|---|---|"
for row in $rows; do
  disks=${row%%:*}; cores=${row##*:}
  : >"$work/l"; : >"$work/f"; : >"$work/c"
  for ((k = 0; k < repeats; ++k)); do
    lammps_run "$disks" "$cores" >>"$work/l"
    fdem_run "$disks" "$cores" >>"$work/f"
    [[ $cores -eq 2 ]] && fdem_capacity "$disks" >>"$work/c"
  done
  l=$(median <"$work/l"); f=$(median <"$work/f")
  c="-"; e="-"
  if [[ -s "$work/c" ]]; then
    c=$(median <"$work/c"); e=$(awk -v a="$f" -v b="$c" 'BEGIN {printf "%.3f", a / b}')
  fi
  printf "| %s | %s | %.3g | %.3g | %.3fx | %s | %s |\n" "$disks" "$cores" "$l" "$f" \
    "$(awk -v a="$f" -v b="$l" 'BEGIN {print a / b}')" "$c" "$e"
  echo "  runs: LAMMPS $(tr '\n' ' ' <"$work/l")/ fdem $(tr '\n' ' ' <"$work/f")/ capacity $(tr '\n' ' ' <"$work/c")" >&2
done
echo
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
