#!/usr/bin/env bash
# The default test suite built with AddressSanitizer and UndefinedBehaviorSanitizer into a second
# build folder, ${TRIDEM_SANITIZE_DIR:-build-sanitize}. Any report fails the run: UBSan does not
# recover, ASan (with LeakSanitizer) stops the process with a non-zero status. The suppression
# file (scripts/sanitize.supp) names third-party libraries only, never project code.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${TRIDEM_SANITIZE_DIR:-build-sanitize}"
# clang-14 with -DTRIDEM_FUZZ=ON (the top-level CMakeLists.txt): every target is compiled with
# -fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined
# -fno-omit-frame-pointer and linked with -fsanitize=address,undefined, so this folder is also the
# fuzz build: .ci/run then links and runs the fuzz targets here (scripts/fuzz.sh), one clang build
# instead of two. clang-14, libfuzzer-14-dev and libomp-14-dev come from scripts/install-deps.sh.
if ! command -v clang++-14 >/dev/null; then
  echo "sanitize.sh: error: clang++-14 not found (scripts/install-deps.sh installs clang-14," \
    "libfuzzer-14-dev and libomp-14-dev)" >&2
  exit 2
fi
# -O1, the sanitizers' usual level: instrumented at -O3 a translation unit compiled 2.3x slower
# (fit/src/evaluator.cpp: 64 s against 28 s). dem/ keeps its own -O3 (dem/CMakeLists.txt), so the
# deposition, whose bits the assembly cache key fingerprints, computes the numbers of the Release
# build. -g1: line tables for the reports.
# Without MPI: OpenMPI's MPI_Init allocates what it never frees, partly inside plugins it unloads
# before exit, whose frames no suppression can name (measured: the 2-rank sweep test's ranks
# reported 121 kB in 3351 allocations from libmpi.so and "<unknown module>"). The sweep then runs
# its cases locally, the path every other sweep test takes.
# Without the Python module: an instrumented extension loads into an uninstrumented python3 only
# with libasan preloaded, and its code is the CLI's, which this suite already runs instrumented.
cmake -S . -B "$build_dir" -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DTRIDEM_FUZZ=ON -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1 -DNDEBUG" \
  -DCMAKE_C_FLAGS_RELEASE="-O1 -g1 -DNDEBUG" -DCMAKE_DISABLE_FIND_PACKAGE_MPI=TRUE \
  -DTRIDEM_PYTHON=OFF "$@"
cmake --build "$build_dir" -j "$(nproc)"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:exitcode=99:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:exitcode=98"
export LSAN_OPTIONS="suppressions=$PWD/scripts/sanitize.supp:print_suppressions=0"
# ctest runs tests side by side on every core while some tests use 2 OpenMP threads: spinning
# barriers then collapse on an oversubscribed machine (docs/dem.md, Benchmark), so threads sleep.
export OMP_WAIT_POLICY=passive
# Left out: the one test that pins a Release build's rounding. The assembly cache key fingerprints
# a tiny deposition's bits, and the -O1 instrumented build computes other last bits (gcc's key was
# ...4b6510d7f6a3767d, the shipped assembly's 7c2c85cbbced3e16): a property of the optimiser, not
# of memory or undefined behaviour. Every other test of the default suite runs.
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" -LE slow \
  -E "^the standard assembly keeps its cache file name$"
