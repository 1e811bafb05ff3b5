#!/usr/bin/env bash
# tridem export lammps -> LAMMPS (Debian's lmp, 2 MPI ranks) -> tridem import lammps, on a
# 300-disc model of 200 steps (docs/lammps.md). Exit 77 (ctest: skipped) without lmp or mpirun.
#   lammps_run.sh TRIDEM WORKDIR CHECK
# CHECK: run    the model under mpirun -n 2, imported; tridem fit --frame last on it exits 0
#        still  gravity off, no slip, rest lengths exact: after 200 steps every disc is where it
#               was exported (1e-9)
#        fall   one free disc under gravity and damping: vy after 1000 steps = -m g / nu (1e-9)
set -euo pipefail
tridem=$1 work=$2 check=$3
command -v lmp > /dev/null || { echo "lmp not installed (Debian: apt-get install lammps)"; exit 77; }
command -v mpirun > /dev/null || { echo "mpirun not installed"; exit 77; }
mpirun_flags=()
[ "$(id -u)" = 0 ] && mpirun_flags+=(--allow-run-as-root)
rm -rf "$work/$check" && mkdir -p "$work/$check" && cd "$work/$check"
tiny="--particles 300 --cover-thickness 10 --assembly-cache $work/cache -q"
model="$tiny --steps 200 --frames 100,200 --windows 100_200"

# Largest |a - b| over the frame's positions of two run files (h5py).
max_moved() {
  /usr/bin/python3 - "$@" <<'PY'
import sys, h5py, numpy as np
with h5py.File(sys.argv[1]) as f:
    x0 = f["particles/initial_position"][:]
    x = f["frames/200/position"][:]
print(np.abs(x - x0).max())
PY
}

case $check in
  run)
    "$tridem" export lammps $model --slip-per-step 1e-3 -o model
    (cd model && mpirun "${mpirun_flags[@]}" -n 2 lmp -in in.tridem -log log.lammps -screen none)
    "$tridem" import lammps model -o run.h5
    "$tridem" fit run.h5 --frame last --no-store --evaluations 200 > fit.txt
    echo "imported and fitted"
    ;;
  still)
    "$tridem" export lammps $model --gravity 0 --slip-per-step 0 --equilibrium settled \
      --rest-length-tolerance 1e-15 -o model
    (cd model && mpirun "${mpirun_flags[@]}" -n 2 lmp -in in.tridem -log log.lammps -screen none)
    "$tridem" import lammps model -o run.h5
    moved=$(max_moved run.h5)
    echo "largest displacement after 200 steps: $moved"
    /usr/bin/python3 -c "import sys; sys.exit(0 if $moved < 1e-9 else 1)"
    ;;
  fall)
    # 1000 steps: t = 50 = 48 relaxation times m / nu of the heaviest disc (exp(-48) ~ 1e-21)
    "$tridem" export lammps $tiny --steps 1000 --frames 1000 --windows none -o model
    # keep the first free disc (molecule 0) and, far from it, the first welded footwall disc (which
    # gives LAMMPS's shrink-wrapped box an extent), no bonds: a disc falling under gravity and damping
    awk 'BEGIN { part = "head" }
         / atoms$/ { print "2 atoms"; next }
         / bonds$/ { print "0 bonds"; next }
         /^Atoms/ { part = "atoms"; print; print ""; next }
         /^Bonds/ { part = "bonds"; next }
         part == "atoms" && NF == 6 && $2 == 0 && !free { $1 = 1; print; free = 1; next }
         part == "atoms" && NF == 6 && $2 == 1 && !footwall { $1 = 2; print; footwall = 1; next }
         part == "head" { print }' model/discs.data > model/one.data
    mv model/one.data model/discs.data
    (cd model && lmp -in in.tridem -log log.lammps -screen none)
    read -r m g nu vy < <(/usr/bin/python3 - <<'PY'
import math, re
data = open("model/discs.data").read().split("Atoms")
atom_type = int(data[1].split("\n", 2)[2].split()[2])   # after the "Atoms # bond" line
masses = dict(l.split() for l in data[0].split("Masses")[1].strip().splitlines())
text = open("model/in.tridem").read()
g = re.search(r"gravity (\S+) vector", text).group(1)
nu = re.search(r"viscous (\S+)", text).group(1)
lines = open("model/dumps/discs.1000.txt").read().splitlines()
print(masses[str(atom_type)], g, nu, next(l for l in lines if l.startswith("1 ")).split()[4])
PY
)
    echo "m $m g $g nu $nu: vy $vy, terminal -m g / nu = $(/usr/bin/python3 -c "print(-$m*$g/$nu)")"
    /usr/bin/python3 -c "import sys; vt = -$m*$g/$nu; sys.exit(0 if abs($vy - vt) <= 1e-9 * abs(vt) else 1)"
    ;;
  *) echo "unknown check $check"; exit 2 ;;
esac
