#!/usr/bin/env bash
# The README's main job: installs what is missing, builds, then
#   1. a trishear forward model of flat beds (out/trishear-fold.h5 + .png),
#   2. the paper's standard DEM model (45 deg fault, breaking strain 0.05): out/standard-45.h5,
#   3. its trishear fits: the last frame (out/standard-45-fit.json) and every frame together with
#      a p/s profile (out/standard-45-history.json), with the overlay and misfit-map figures.
# Set TRIDEM_MAIN_STEPS to shorten the DEM run (default: the paper's 1,056,000 steps).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
tridem="${TRIDEM_BUILD_DIR:-build}/apps/tridem"
out="${TRIDEM_OUT:-out}"
mkdir -p "$out"
# All cores (measured on the 2-core build machine: 7.2e7 particle-steps/s on 1 thread, 1.19e8 on 2).
threads=${TRIDEM_MAIN_THREADS:-$(nproc)}

echo "== trishear forward model: dip 45, p/s 2, apex 60, slip 26.4"
"$tridem" trishear --dip 45 --ps 2 --apex 60 --slip 26.4 --tip 0,0 \
  --beds 4,8,12,16,20,24,28,32,36,40 --x-range -60,60 --dx 0.5 \
  -o "$out/trishear-fold.h5" --plot "$out/trishear-fold.png"

steps_flag=()
if [ -n "${TRIDEM_MAIN_STEPS:-}" ]; then
  # A shorter run keeps the paper's frames and displacement windows at the same fractions of the
  # slip (330,000 ... 1,056,000 and 132000_165000, 660000_693000 of 1,056,000 steps).
  s=$TRIDEM_MAIN_STEPS
  at() { echo $(( s * $1 / 1056000 > 0 ? s * $1 / 1056000 : 1 )); }
  steps_flag=(--steps "$s" --frames "$(at 330000),$(at 660000),$(at 858000),$s"
              --windows "$(at 132000)_$(at 165000),$(at 660000)_$(at 693000)")
fi
echo "== DEM standard model (data/scenarios/standard-45.toml) on $threads threads"
"$tridem" simulate --config data/scenarios/standard-45.toml "${steps_flag[@]}" \
  --threads "$threads" -o "$out/standard-45.h5"
"$tridem" plot "$out/standard-45.h5" --frame last -o "$out/standard-45.png"

echo "== trishear fit of the last frame"
"$tridem" fit "$out/standard-45.h5" --frame last -o "$out/standard-45-fit.json"
echo "== trishear fit of every frame together, with a p/s profile"
"$tridem" fit "$out/standard-45.h5" --frame all --profile-ps 11 -o "$out/standard-45-history.json" \
  --plot "$out/standard-45-fit-overlay.png" --plot-map "$out/standard-45-fit-map.png"
echo "outputs in $out/"
