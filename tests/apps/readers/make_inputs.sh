#!/usr/bin/env bash
# The readers tests' inputs (ctest fixture "readers"): a tiny run file with its XDMF sidecar and a
# tiny two-case study folder with fits, tables and statements, made by the built tridem.
#     make_inputs.sh TRIDEM DIR
set -euo pipefail
tridem=$1 dir=$2
rm -rf "$dir"
mkdir -p "$dir"
cd "$dir"
export TRIDEM_ASSEMBLY_CACHE="$dir/cache"
tiny=(--particles 300 --cover-thickness 10 --steps 4000 --slip-per-step 1e-3 --tip-every 250)
"$tridem" simulate "${tiny[@]}" --frames 1000,2000,4000 --windows 1000_2000 --threads 1 -q -o run.h5
"$tridem" sweep --breaking-strain 0.02,0.1 --dip 45 --set particles=300 --set cover-thickness=10 \
  --set steps=4000 --set slip-per-step=1e-3 --set 'frames=[1000,2000,4000]' --set 'windows=["1000_2000"]' \
  --set tip-every=250 --fit-arg=--evaluations=200 --fit-arg=--starts=1 --fit-arg=--map=6x5 \
  --jobs 2 --threads 1 --quiet -o study
