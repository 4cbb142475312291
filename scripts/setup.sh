#!/usr/bin/env bash
# Installs what a fresh Debian 12 machine is missing, then configures and builds fdem.
# Usage: scripts/setup.sh [build-dir]   (default: build)
# Extra CMake options come from FDEM_CMAKE_OPTIONS, e.g. FDEM_CMAKE_OPTIONS="-DFDEM_NATIVE=OFF"
# (docs/building.md lists them; CI sets -DFDEM_WERROR=ON).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"

# Build: compiler, CMake, libraries. Tests: GoogleTest, Python with h5py/numpy/matplotlib
# (the pictures test), gmsh (a test meshes a slope with it). CI: clang-format
# (scripts/check_format.sh). ParaView tests: pvpython, Xvfb and ffmpeg (scripts/paraview_view.py).
# FE² over MPI ranks (FDEM_MPI, docs/building.md): OpenMPI; HDF5 stays the serial libhdf5-dev.
packages=(g++ cmake make git pkg-config libeigen3-dev libcgal-dev libhdf5-dev libgtest-dev
          nlohmann-json3-dev python3-h5py python3-numpy python3-matplotlib clang-format
          gmsh paraview python3-paraview xvfb xauth ffmpeg
          openmpi-bin libopenmpi-dev)
# Fuzzing (-DFDEM_FUZZ=ON, docs/reliability.md): clang with libFuzzer and its OpenMP runtime.
[[ "${FDEM_CMAKE_OPTIONS:-}" == *FDEM_FUZZ=ON* ]] && packages+=(clang libclang-rt-dev libomp-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi

# shellcheck disable=SC2086  # FDEM_CMAKE_OPTIONS is a list of words
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release ${FDEM_CMAKE_OPTIONS:-} >/dev/null
cmake --build "$build" -j "$(nproc)"
