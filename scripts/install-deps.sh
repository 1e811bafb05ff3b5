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
  clang-format         # scripts/check-format.sh (clang-format 14)
  libopenmpi-dev openmpi-bin  # optional: `tridem sweep` over MPI ranks (Open MPI)
  pybind11-dev python3-dev python3-numpy  # the Python module tridem (docs/python.md)
  python3-pytest                          # its tests (tests/python)
  jupyter-nbconvert python3-ipykernel     # docs/examples/field-workflow.ipynb run headless
)
# Optional test tools: the programs users read tridem's files with (tests labelled "readers"),
# and LAMMPS (tests labelled "lammps"); each test is skipped with a message where its program is
# absent. Not installed when
# TRIDEM_NO_READERS=1; a failure to install them is a warning, not an error.
optional=(
  python3-h5py python3-matplotlib python3-pil  # docs/examples/read_run.py; the screenshot check
  paraview python3-paraview xvfb                # run.xdmf opened by `xvfb-run pvbatch`
  chromium                                      # `tridem report` rendered headless
  lammps openmpi-bin                            # tests/apps/lammps: lmp under mpirun -n 2
  clang-14 libfuzzer-14-dev libomp-14-dev       # scripts/sanitize.sh, scripts/fuzz.sh (.ci/run)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

missing_optional=()
if [ "${TRIDEM_NO_READERS:-0}" != 1 ]; then
  for p in "${optional[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing_optional+=("$p")
    fi
  done
fi

if [ ${#missing[@]} -eq 0 ] && [ ${#missing_optional[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
if [ ${#missing_optional[@]} -gt 0 ]; then
  echo "install-deps: installing the optional test tools ${missing_optional[*]}"
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing_optional[@]}" ||
    echo "install-deps: warning: optional test tools not installed; their tests will be skipped"
fi
