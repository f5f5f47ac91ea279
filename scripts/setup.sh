#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine for pcl_mlwave: installs the apt packages, configures with Ninja in
# Release and builds. Idempotent: a second run with nothing changed only checks and takes seconds.
# Usage: scripts/setup.sh [build directory, default build]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"

packages=(
  build-essential cmake ninja-build ccache pkg-config
  libpcl-dev libceres-dev libosd-dev libvtk9-dev libcgal-dev libeigen3-dev
  libgtest-dev libgmock-dev libbenchmark-dev libnanoflann-dev libyaml-cpp-dev libcli11-dev zlib1g-dev
  clang-14 libclang-rt-14-dev
  python3-dev python3-numpy python3-pytest pybind11-dev
  xvfb xauth
  dpkg-dev file
  munge slurmctld slurmd slurm-client
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
# Two cores and 24 GiB: two jobs keep the heavy PCL/CGAL units within memory.
cmake --build "$build" -- -j"$(nproc)"
echo "setup: build ready in $build"
