#!/usr/bin/env bash
# One pytest file of the Python module's tests, for ctest: exits 77 (ctest: skipped) with a
# message where pytest or NumPy is missing.
#     run_pytest.sh PYTHON TEST_FILE
set -uo pipefail
python=$1 test_file=$2
if ! "$python" -c "import pytest, numpy" 2>/dev/null; then
  echo "skipped: $python lacks pytest or numpy (Debian: python3-pytest python3-numpy)"
  exit 77
fi
exec "$python" -m pytest -q -p no:cacheprovider "$test_file"
