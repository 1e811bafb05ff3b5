#!/usr/bin/env bash
# Installs tridem's build and run-time dependencies from Debian 12 packages.
# Safe to run again: packages already present are left alone, and apt is only
# called when something is missing.
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libeigen3-dev        # Eigen 3.4
  libceres-dev         # Ceres 2.1
  libnlopt-cxx-dev     # NLopt 2.7 (C++ API)
  libhdf5-dev          # HDF5 1.10 (C API)
  libcli11-dev         # CLI11 2.1
  libtomlplusplus-dev  # toml++ 3.3 (config and study files)
  catch2               # Catch2 2.13
  libcairo2-dev        # cairo (PNG/SVG/PDF figures)
  nlohmann-json3-dev   # nlohmann-json 3.11
  libopenmpi-dev openmpi-bin  # optional: `tridem sweep` over MPI ranks (Open MPI)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
