#!/usr/bin/env bash
# The threaded tests under ThreadSanitizer (docs/reliability.md "Sanitizers"), in a build
# folder of their own: clang with LLVM's OpenMP (libomp) and its Archer tool, which gives
# TSan the ordering of OpenMP's barriers, reductions and critical sections (GCC's libgomp
# tells TSan nothing of them). A race stops nothing: each program must end with no report.
# Usage: scripts/tsan.sh [build-dir]   (default build-tsan; needs clang and libomp-dev)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build-tsan}"
# -O1: a Debug build with its flags replaced (compiles several times faster than -O3)
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DFDEM_SANITIZE=thread -DCMAKE_BUILD_TYPE=Debug \
  "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1" "-DCMAKE_C_FLAGS_DEBUG=-O1 -g1" ${FDEM_CMAKE_OPTIONS:-} >/dev/null
archer=$(ls /usr/lib/llvm-*/lib/libarcher.so 2>/dev/null | tail -1)
[ -n "$archer" ] || { echo "tsan: libarcher.so not found (Debian package libomp-dev)"; exit 1; }
export OMP_TOOL_LIBRARIES="$archer" OMP_NUM_THREADS=2 HDF5_USE_FILE_LOCKING=FALSE
export TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=0 suppressions=$root/scripts/tsan.supp}"
# program and the tests of it that run on several threads
runs=("dem/dem_test_threads:*"
      "coupling/coupling_test_surface_threads:*"
      "coupling/bridging/bridging_test_momentum_threads:*"
      "coupling/fe2/fe2_test_fe2_lame:Fe2Lame.OneThreadEqualsTwoThreads")
targets=()
for r in "${runs[@]}"; do p="${r%%:*}"; targets+=("$(basename "$p")"); done
cmake --build "$build" -j "$(nproc)" --target "${targets[@]}"
failed=0
for r in "${runs[@]}"; do
  p="${r%%:*}"; filter="${r#*:}"
  log="$build/tsan_$(basename "$p").log"
  (cd "$build" && "tests/$p" --gtest_brief=1 --gtest_filter="$filter") >"$log" 2>&1 || failed=1
  n=$(grep -c "WARNING: ThreadSanitizer" "$log" || true)
  echo "tsan: $p ($filter): $n reports (log $log)"
  [ "$n" -eq 0 ] || failed=1
done
[ "$failed" -eq 0 ] && echo "tsan: every threaded test passed with no report"
exit "$failed"
