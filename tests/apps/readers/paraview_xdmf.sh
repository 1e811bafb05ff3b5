#!/usr/bin/env bash
# Opens RUN.xdmf in ParaView under a virtual display (paraview_xdmf.py checks points, arrays and
# time steps). Exit 77 (ctest: skipped) when xvfb-run or pvbatch is missing.
#     paraview_xdmf.sh RUN.xdmf POINTS STEPS
set -euo pipefail
for tool in xvfb-run pvbatch; do
  if ! command -v "$tool" > /dev/null; then
    echo "skipped: $tool not found (Debian packages paraview python3-paraview xvfb; scripts/install-deps.sh)"
    exit 77
  fi
done
xvfb-run -a pvbatch "$(dirname "$0")/paraview_xdmf.py" "$@" 2>&1
