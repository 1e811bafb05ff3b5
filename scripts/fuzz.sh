#!/usr/bin/env bash
# The libFuzzer targets of every reader of user input (tests/fuzz, docs/fuzzing.md), built with
# clang-14 under AddressSanitizer and UndefinedBehaviorSanitizer into ${TRIDEM_FUZZ_DIR:-build-fuzz}
# and each run for ${TRIDEM_FUZZ_SECONDS:-60} s from its committed seed corpus
# (tests/fuzz/corpus/<target>/, read only: new inputs go to the build folder), two at a time
# (${TRIDEM_FUZZ_JOBS:-nproc}). A crash, a sanitizer report, a leak, an uncaught exception, an input
# slower than -timeout or an allocation over the memory limits fails the run; the input is then
# in <build>/fuzz/<target>/ (crash-*, leak-*, timeout-*, oom-*) and its log beside it.
# Usage: scripts/fuzz.sh [target ...]   (default: every target)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${TRIDEM_FUZZ_DIR:-build-fuzz}"
seconds="${TRIDEM_FUZZ_SECONDS:-60}"
jobs="${TRIDEM_FUZZ_JOBS:-$(nproc)}"
targets=(simulate_toml study_toml pairs_csv traces_csv bed_elevations_csv growth_traces_csv
  fit_json run_file assembly_file)
[ $# -gt 0 ] && targets=("$@")
# The libraries at -O1 -g1 as in scripts/sanitize.sh (dem/ keeps its -O3), without MPI and
# without the test suite: only the libraries the targets link are built. A folder already
# configured with TRIDEM_FUZZ=ON (CI: scripts/sanitize.sh's build-sanitize/) is used as it is.
if ! grep -qs '^TRIDEM_FUZZ:BOOL=ON$' "$build_dir/CMakeCache.txt"; then
  cmake -S . -B "$build_dir" -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
    -DTRIDEM_FUZZ=ON -DTRIDEM_BUILD_TESTS=OFF -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELEASE="-O1 -g1 -DNDEBUG" \
    -DCMAKE_DISABLE_FIND_PACKAGE_MPI=TRUE >/dev/null
fi
cmake --build "$build_dir" -j "$(nproc)" --target "${targets[@]/#/fuzz_}"

export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/sanitize.supp:print_suppressions=0"
export OMP_NUM_THREADS=1
out="$build_dir/fuzz"
mkdir -p "$out"
# One target: its new inputs in $out/<target>/corpus (first corpus folder: libFuzzer writes there),
# the seeds read from the committed folder; -timeout for a hang (an input taking 30 s; the slowest
# legitimate one, a study of the 1000 cases allowed, takes 7-12 s here), -rss_limit_mb and
# -malloc_limit_mb for an allocation sized by a damaged file.
fuzz_one() {
  local target="$1" dir="$out/$1"
  mkdir -p "$dir/corpus"
  if "$build_dir/tests/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=30 \
    -rss_limit_mb=2048 -malloc_limit_mb=1024 -print_final_stats=1 -artifact_prefix="$dir/" \
    "$dir/corpus" "tests/fuzz/corpus/$target" >"$dir/log" 2>&1; then
    echo "$target: ok"
  else
    echo "$target: FAILED (log: $dir/log)"
    tail -40 "$dir/log"
    return 1
  fi
}
export -f fuzz_one
export build_dir seconds out
status=0
printf '%s\n' "${targets[@]}" | xargs -P "$jobs" -I{} bash -c 'fuzz_one {}' || status=1
# Per target: executions, the corpus (seeds + new inputs), coverage at the end.
for target in "${targets[@]}"; do
  log="$out/$target/log"
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  final=$(grep -E '^#[0-9]+.*(DONE|cov:)' "$log" | tail -1 | grep -oE 'cov: [0-9]+ ft: [0-9]+' || true)
  files=$(($(ls "$out/$target/corpus" | wc -l) + $(ls "tests/fuzz/corpus/$target" | wc -l)))
  echo "$target: ${execs:-?} executions, corpus $files files, ${final:-no coverage line}"
done
exit $status
