#!/usr/bin/env bash
# Executes docs/examples/field-workflow.ipynb headless into the build folder, for ctest: exits 77
# (ctest: skipped) with a message where jupyter nbconvert or the Python 3 kernel is missing.
#     run_notebook.sh PYTHON NOTEBOOK OUTPUT_DIR
set -uo pipefail
python=$1 notebook=$2 out=$3
if ! "$python" -c "import nbconvert, ipykernel, matplotlib" 2>/dev/null; then
  echo "skipped: $python lacks nbconvert, ipykernel or matplotlib (Debian: jupyter-nbconvert python3-ipykernel python3-matplotlib)"
  exit 77
fi
mkdir -p "$out"
# The notebook's working folder is its own (docs/examples), where it finds ../../data.
exec "$python" -m jupyter nbconvert --to notebook --execute --ExecutePreprocessor.timeout=300 \
  --ExecutePreprocessor.kernel_name=python3 --output-dir "$out" "$notebook"
