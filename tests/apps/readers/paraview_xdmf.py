"""Run by `xvfb-run pvbatch`: opens run.xdmf with ParaView's XDMF 3 reader and checks what a user
sees: the point count, the point arrays and the time steps.

    pvbatch paraview_xdmf.py RUN.xdmf POINTS STEPS
"""
import os
import sys

from paraview.simple import OpenDataFile, UpdatePipeline

# An absolute path: given a bare file name, ParaView's XDMF 3 reader looks for the HDF5 file at
# "run.xdmfrun.h5" (ParaView 5.11).
xdmf, want_points, want_steps = os.path.abspath(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
reader = OpenDataFile(xdmf)
if reader is None:
    sys.exit(f"ParaView found no reader for {xdmf}")
times = list(reader.TimestepValues)
failures = []
if len(times) != want_steps:
    failures.append(f"{len(times)} time steps, expected {want_steps}")
want_arrays = {"bed", "kind", "mass", "radius", "velocity"}
for t in times:
    UpdatePipeline(time=t, proxy=reader)
    info = reader.GetDataInformation()
    arrays = {reader.PointData.GetArray(k).GetName() for k in range(len(reader.PointData))}
    if info.GetNumberOfPoints() != want_points:
        failures.append(f"time {t}: {info.GetNumberOfPoints()} points, expected {want_points}")
    if not want_arrays <= arrays:
        failures.append(f"time {t}: arrays {sorted(arrays)}, expected {sorted(want_arrays)}")
print(f"{xdmf}: {len(times)} time steps {times}, {want_points} points, arrays {sorted(want_arrays)}")
if failures:
    sys.exit("; ".join(failures))
