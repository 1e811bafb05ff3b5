"""The h5py example of docs/run-file.md (docs/examples/read_run.py) run on a run file: it must read
the file, print its summary line and write the frame as a PNG.

    /usr/bin/python3 h5py_example.py SOURCE_DIR RUN.h5 OUT_DIR
Exit 77 (ctest: skipped) when h5py or matplotlib is missing.
"""
import os
import subprocess
import sys

try:
    import h5py  # noqa: F401
    import matplotlib  # noqa: F401
except ImportError as e:
    print(f"skipped: {e} (install python3-h5py python3-matplotlib; scripts/install-deps.sh)")
    sys.exit(77)

source, run, out = sys.argv[1:4]
png = os.path.join(out, "h5py-frame.png")
if os.path.exists(png):
    os.remove(png)
done = subprocess.run([sys.executable, os.path.join(source, "docs/examples/read_run.py"), run, png],
                      capture_output=True, text=True, timeout=120)
print(done.stdout, done.stderr, sep="")
if done.returncode != 0:
    sys.exit(f"the example exited with {done.returncode}")
with h5py.File(run, "r") as f:
    discs, last = int(f.attrs["particles"]), max(f["frames"], key=int)
if not done.stdout.startswith(f"frame {last}: {discs} discs"):
    sys.exit(f"expected 'frame {last}: {discs} discs' in the summary")
with open(png, "rb") as f:
    if f.read(8) != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"{png} is not a PNG")
print(f"ok: {png}")
