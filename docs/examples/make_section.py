#!/usr/bin/python3
"""Makes the digitised section of docs/examples/field-workflow.ipynb from a tridem run:

    tridem simulate --config data/scenarios/standard-45.toml --steps 528000 --frames 528000 \\
        --threads 2 -q -o runs/standard-45-half.h5
    PYTHONPATH=build/apps/python /usr/bin/python3 docs/examples/make_section.py \\
        runs/standard-45-half.h5 data/sections/standard-45-half

writes <prefix>-horizons.csv (bed,x,y: the frame's pre-growth bed tops, as `tridem fit
--observe horizons` reads them, apps/io/run_observe.cpp), <prefix>-elevations.csv
(bed,elevation: each bed's restored level) and <prefix>-fault.csv (x,y,dip_deg: where the fault
leaves the basement, the initial tip, and its dip: what a section shows of the fault), each with
'#' lines saying where it came from.
"""
import sys

import tridem


def main(run_file, prefix, frame="last"):
    with tridem.run.open(run_file) as run:
        h = run.horizons(frame)
        step = run.frame(frame).step
        a = run.attributes
        slip = run.frame(frame).slip
    source = (f"# tridem {tridem.__version__}: the pre-growth bed tops of {run_file} at step {step} "
              f"(slip {slip:.6g}; fault dip {a['fault_dip_deg']:g} deg, breaking strain "
              f"{a['breaking_strain']:g}, {a['particles']} discs), docs/examples/make_section.py\n")
    with open(prefix + "-horizons.csv", "w") as f:
        f.write(source + "# length unit: the DEM's lattice unit (1 unit = 250 m in Finch et al. 2003)\n")
        f.write("bed,x,y\n")
        for b, x, y in zip(h["bed"], h["x"], h["y"]):
            f.write(f"{int(b)},{x!r},{y!r}\n")
    with open(prefix + "-elevations.csv", "w") as f:
        f.write(source + "# each bed's restored (initial) top elevation\n")
        f.write("bed,elevation\n")
        for b, z in sorted(h["elevation"].items()):
            f.write(f"{int(b)},{z!r}\n")
    with open(prefix + "-fault.csv", "w") as f:
        f.write(source + "# the basement fault's corner (the initial trishear tip) and dip\n")
        f.write("x,y,dip_deg\n")
        f.write(f"{a['tip_x']!r},{a['tip_y']!r},{a['fault_dip_deg']!r}\n")
    print(f"{prefix}-horizons.csv: {len(h['bed'])} points of {len(h['elevation'])} beds")


if __name__ == "__main__":
    main(*sys.argv[1:])
