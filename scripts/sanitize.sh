#!/usr/bin/env bash
# The default test suite built with AddressSanitizer and UndefinedBehaviorSanitizer into a second
# build folder, ${TRIDEM_SANITIZE_DIR:-build-sanitize}. Any report fails the run: UBSan does not
# recover, ASan (with LeakSanitizer) stops the process with a non-zero status. The suppression
# file (scripts/sanitize.supp) names third-party libraries only, never project code.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${TRIDEM_SANITIZE_DIR:-build-sanitize}"
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
# The Release optimisation (-O3, -march=native): the assembly cache key holds a fingerprint of a
# deposition, whose last bits depend on the optimiser (an -O1 build gives another hash and fails
# "the standard assembly keeps its cache file name"); line tables for the reports.
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O3 -g1 -DNDEBUG" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" "$@"
cmake --build "$build_dir" -j "$(nproc)"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:exitcode=99:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:exitcode=98"
export LSAN_OPTIONS="suppressions=$PWD/scripts/sanitize.supp:print_suppressions=0"
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" -LE slow
