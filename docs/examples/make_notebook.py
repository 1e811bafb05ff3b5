#!/usr/bin/python3
"""Writes docs/examples/field-workflow.ipynb (unexecuted) from the cells below:
    /usr/bin/python3 docs/examples/make_notebook.py"""
import os

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

cells = [
    new_markdown_cell("""# A field workflow: fit trishear to a digitised section and restore it

A structural geologist's path through tridem from Python (docs/python.md): read a section's
horizon traces (a CSV of bed, x, y), fit the trishear kinematic model (`tridem.fit.traces`, the
same code as `tridem fit --traces`), look at the fit, the (p/s, apex) misfit map and the p/s
interval, and restore the section with the fitted model (`tridem.trishear.backward`).

**The section** (`data/sections/standard-45-half-horizons.csv`) is one of tridem's own DEM runs
read as a geologist would digitise it: the tops of the marker beds of the paper's standard model
(45 deg basement fault, breaking strain 0.05, Finch et al. 2003) halfway through its slip, made by

    tridem simulate --config data/scenarios/standard-45.toml --steps 528000 --frames 528000 \\
        --threads 2 -q -o runs/standard-45-half.h5
    PYTHONPATH=build/apps/python /usr/bin/python3 docs/examples/make_section.py \\
        runs/standard-45-half.h5 data/sections/standard-45-half

(the bed tops are those `tridem fit --observe horizons` fits; `...-elevations.csv` holds each
bed's restored level, `...-fault.csv` where the fault leaves the basement and its dip, what the
section shows of the fault). Lengths are the DEM's unit (1 unit = 250 m). Run from `docs/examples/` with
`PYTHONPATH=build/apps/python` (ctest does: `ctest -R notebook`)."""),
    new_code_cell("""import os, time
import numpy as np
import matplotlib.pyplot as plt
%matplotlib inline
import tridem

data = os.path.join(os.environ.get("TRIDEM_SOURCE_DIR", "../.."), "data", "sections")
section_csv = os.path.join(data, "standard-45-half-horizons.csv")
elevations_csv = os.path.join(data, "standard-45-half-elevations.csv")
def read_csv(path):  # tridem's CSV: a header line, '#' lines are comments
    lines = [l for l in open(path) if l.strip() and not l.startswith("#")]
    names = lines[0].strip().split(",")
    values = np.array([[float(v) for v in l.split(",")] for l in lines[1:]])
    return np.rec.fromarrays(values.T, names=names)  # columns by name, rows by mask

section = read_csv(section_csv)
elev = read_csv(elevations_csv)
elevation = {int(b): float(z) for b, z in zip(elev["bed"], elev["elevation"])}
fault = read_csv(os.path.join(data, "standard-45-half-fault.csv"))[0]
beds = np.unique(section["bed"]).astype(int)
print(f"tridem {tridem.__version__}: {len(section)} points on {len(beds)} beds")"""),
    new_code_cell("""fig, ax = plt.subplots(figsize=(10, 3.6))
for b in beds:
    s = section[section["bed"] == b]
    ax.plot(s["x"], s["y"], ".", ms=3, label=f"bed {b}")
ax.set_aspect("equal"); ax.set_xlabel("x [unit = 250 m]"); ax.set_ylabel("y")
ax.set_title("The digitised section: bed tops")
ax.plot(fault["x"], fault["y"], "k^", ms=8, label="fault at the basement")
ax.legend(ncol=6, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.3))
plt.show()"""),
    new_markdown_cell("""## Fit

Traces mode with the beds' known restored elevations (`bed_elevations`), the fault's dip and
its tip where the section shows it leaving the basement held (`dip`, `fix`), p/s, apex and slip
free, a p/s profile and a bootstrap over the beds (200 resamples) for the p/s interval. With the
tip free as well, horizons alone do not pin it: the fit then slides the tip and trades it
against p/s (two minima, `ambiguous`), as docs/fit.md says of horizon-only fits."""),
    new_code_cell("""t0 = time.perf_counter()
fit = tridem.fit.traces(section_csv, dip=fault["dip_deg"], bed_elevations=elevations_csv,
                        fix={"tip_x": fault["x"], "tip_y": fault["y"]},
                        profile_ps=13, bootstrap=200, map="25x25")
print(f"fitted in {time.perf_counter() - t0:.1f} s:", fit)
for p, v in fit.values.items():
    print(f"  {p:9s} {v:10.4g}  sigma {fit.sigmas.get(p, float('nan')):.3g}")
print("converged:", fit.converged, "-", fit.termination)
print("free:", fit.free, " at a bound:", fit.at_bound, " minima:", len(fit.minima),
      " ambiguous:", fit.ambiguous)
ps_ci = fit.intervals["ps"]
print("p/s: median {:.3g}, 68 % [{:.3g}, {:.3g}], 95 % [{:.3g}, {:.3g}] (bootstrap over beds)".format(
    ps_ci["median"], *ps_ci["ci68"], *ps_ci["ci95"]))"""),
    new_markdown_cell("""This is the fit `tridem fit runs/standard-45-half.h5 --observe horizons` makes of the
run itself (the same bed tops and elevations, the tip held at the basement corner): the values
agree to the last digit. The model's beds drawn with the fitted parameters:"""),
    new_code_cell("""v = fit.values
model = dict(dip=v["fault_deg"], ps=v["ps"], apex=v["apex_deg"], slip=v["slip"], s=v["s"],
             tip=(v["tip_x"], v["tip_y"]))
x0, x1 = section["x"].min(), section["x"].max()
flat = tridem.trishear.forward(beds=[elevation[b] for b in beds], x_range=(x0 - 20, x1), dx=0.25,
                               **model)
fig, ax = plt.subplots(figsize=(10, 3.6))
ax.plot(section["x"], section["y"], ".", ms=2, color="0.35", label="section (bed tops)")
for k in range(len(beds)):
    b = flat.final[flat.bed == k]
    ax.plot(b[:, 0], b[:, 1], "-", lw=1, color="tab:orange", label="trishear fit" if k == 0 else None)
tip1 = flat.final_tip
d = np.radians(v["fault_deg"])
ax.plot([v["tip_x"] - 12 * np.cos(d), tip1[0]], [v["tip_y"] - 12 * np.sin(d), tip1[1]], "k-",
        lw=2, label="fault, propagated to its final tip")
ax.set_xlim(x0, x1); ax.set_ylim(-12, None); ax.set_aspect("equal")
ax.legend(ncol=3, fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.3))
ax.set_title(f"Best fit: p/s {v['ps']:.2f}, apex {v['apex_deg']:.0f} deg, slip {v['slip']:.2f}, "
             f"rms {fit.rms:.3f}")
plt.show()"""),
    new_code_cell("""m = fit.misfit_map
fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
c = a1.contourf(m["ps"], m["apex_deg"], m["rms"].T, levels=20, cmap="viridis")
fig.colorbar(c, ax=a1, label="rms misfit [unit]")
a1.plot(m["minimum"]["ps"], m["minimum"]["apex_deg"], "s", mfc="none", mec="red", ms=11,
        label="map minimum")
a1.plot(v["ps"], v["apex_deg"], "o", color="orange", ms=5, label="best fit")
a1.set_xlabel("p/s"); a1.set_ylabel("apex [deg]"); a1.legend(fontsize=8)
a1.set_title("Misfit map (other parameters at the best fit)")
prof = fit.ps_profile
a2.plot(prof["ps"], prof["rms"], "o-", label="p/s profile (others re-fitted)")
a2.axvspan(*ps_ci["ci95"], color="tab:blue", alpha=0.15, label="bootstrap 95 %")
a2.axvspan(*ps_ci["ci68"], color="tab:blue", alpha=0.25, label="bootstrap 68 %")
a2.axvline(v["ps"], color="orange", label="best fit")
a2.set_xlabel("p/s"); a2.set_ylabel("rms misfit [unit]"); a2.legend(fontsize=8)
a2.set_title("The p/s interval")
plt.tight_layout(); plt.show()"""),
    new_markdown_cell("""## Restore

The section's points moved backward through the fitted fold: beds that restore flat at their
known elevations say the model explains the section (the residual scatter is the DEM's discs,
about a disc radius)."""),
    new_code_cell("""pts = np.column_stack([section["x"], section["y"]])
restored = tridem.trishear.backward(pts, bed=section["bed"].astype(int), **model)
fig, ax = plt.subplots(figsize=(10, 3.6))
ax.plot(pts[:, 0], pts[:, 1], ".", ms=2, color="0.75", label="deformed")
ax.plot(restored.final[:, 0], restored.final[:, 1], ".", ms=2, color="tab:green", label="restored")
for b in beds:
    ax.axhline(elevation[b], color="k", lw=0.5)
ax.set_aspect("equal")
ax.legend(ncol=2, fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.3), markerscale=4)
ax.set_title("Restored with the fitted trishear model (lines: the beds' known elevations)")
plt.show()
for b in beds:
    y = restored.final[restored.bed == b, 1]
    print(f"bed {b}: restored y - elevation: mean {np.mean(y - elevation[b]):+.3f}, "
          f"rms {np.sqrt(np.mean((y - elevation[b]) ** 2)):.3f}")"""),
]
nb = new_notebook(cells=cells, metadata={
    "kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}})
out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "field-workflow.ipynb")
nbformat.write(nb, out)
print("wrote", out)
