#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs the default suite.
# Slow physics tests are tagged [.slow] and run only with: ctest -L slow (see README).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
ctest --test-dir "${TRIDEM_BUILD_DIR:-build}" --output-on-failure -j "$(nproc)" -LE slow
