#!/usr/bin/env bash
# How the HDF5 seeds of tests/fuzz/corpus/{run_file,assembly_file} were made (docs/fuzzing.md):
# tiny `tridem simulate` runs (150 discs, a few thousand steps), one with growth strata, one
# with a stored fit. Usage: tests/fuzz/make_hdf5_seeds.sh TRIDEM_EXE (rewrites the seeds).
set -euo pipefail
tridem="$1"
here="$(cd "$(dirname "$0")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
export OMP_NUM_THREADS=1
small="--particles 150 --cover-thickness 6 --slip-per-step 1e-3 --tip-every 500 -q --threads 1"
"$tridem" simulate $small --steps 2000 --frames 1000,2000 --windows 1000_2000 \
  --assembly-cache "$work/cache" -o "$work/run.h5"
"$tridem" simulate $small --steps 2000 --frames 2000 --windows none --growth-rate 0.5 \
  --assembly-cache "$work/cache" -o "$work/growth.h5"
cp "$work/run.h5" "$work/fitted.h5"
"$tridem" fit "$work/fitted.h5" >/dev/null
mkdir -p "$here/corpus/run_file" "$here/corpus/assembly_file"
cp "$work/run.h5" "$work/growth.h5" "$work/fitted.h5" "$here/corpus/run_file/"
cp "$work"/cache/assembly-*.h5 "$here/corpus/assembly_file/"
ls -l "$here/corpus/run_file" "$here/corpus/assembly_file"
