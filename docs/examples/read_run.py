#!/usr/bin/python3
"""Read a tridem run file with h5py and draw one frame (docs/run-file.md is the layout).

    /usr/bin/python3 docs/examples/read_run.py run.h5 frame.png [STEP]

Draws the discs of frame STEP (default: the last stored frame) at their true radii, coloured by
marker bed, welded discs grey, and the bonds broken by that step as red segments; prints one
summary line. Needs h5py, numpy and matplotlib (Debian: python3-h5py python3-matplotlib).
"""
import sys

import h5py
import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt
from matplotlib.collections import LineCollection, PatchCollection
from matplotlib.patches import Circle
import numpy as np

KIND_FREE = 0  # /particles/kind: 0 free, 1 welded footwall, 2 welded hanging wall


def main(run_file, figure, step=None):
    with h5py.File(run_file, "r") as f:
        frames = f["frames"]
        step = str(step) if step is not None else max(frames, key=int)
        frame = frames[step]
        xy = frame["position"][:]                       # (N, 2), length units (1 unit = 250 m)
        radius = f["particles/radius"][:]
        bed = f["particles/bed"][:]
        kind = f["particles/kind"][:]
        pairs = f["bonds/pairs"][:]                     # (M, 2) disc indices
        broken = ~frame["bond_intact"][:].astype(bool)  # broken by this step
        slip = frame.attrs["slip"]
        dip = f.attrs["fault_dip_deg"]

    colours = np.where(bed % 2 == 0, "#4a78c0", "#f0b050").astype(object)
    colours[kind != KIND_FREE] = "#555555"
    discs = PatchCollection([Circle(p, r) for p, r in zip(xy, radius)], facecolors=list(colours),
                            edgecolors="black", linewidths=0.2)
    fig, ax = plt.subplots(figsize=(10, 6))
    ax.add_collection(discs)
    ax.add_collection(LineCollection(xy[pairs[broken]], colors="red", linewidths=1.0))
    ax.set_xlim(xy[:, 0].min() - 1, xy[:, 0].max() + 1)
    ax.set_ylim(xy[:, 1].min() - 1, xy[:, 1].max() + 1)
    ax.set_aspect("equal")
    ax.set_xlabel("x [length units; 1 = 250 m]")
    ax.set_ylabel("y [length units]")
    ax.set_title(f"{run_file}: step {step}, slip {slip:.3g}, dip {dip:g} deg, {broken.sum()} bonds broken")
    fig.savefig(figure, dpi=100)
    print(f"frame {step}: {len(xy)} discs, {len(pairs)} bonds, {broken.sum()} broken, slip {slip:.6g} -> {figure}")


if __name__ == "__main__":
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2], sys.argv[3] if len(sys.argv) == 4 else None)
