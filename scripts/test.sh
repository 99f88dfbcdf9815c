#!/usr/bin/env bash
# Sets everything up and runs the whole test suite: every ctest label in the Release build,
# then the fast unit tests once more under AddressSanitizer and UBSan (build-asan/), then a
# short fuzzing run of the input readers (scripts/fuzz.sh, build-fuzz/).
set -euo pipefail
cd "$(dirname "$0")/.."
# Each phase's wall time on stderr, so that where the time goes is seen in every run.
phase_start=$SECONDS
phase_done() { echo "test.sh: $1: $((SECONDS - phase_start)) s" >&2; phase_start=$SECONDS; }

bash scripts/build.sh -DMONOVBI_SLOW_TESTS=ON
phase_done "Release build"
ctest --test-dir build --output-on-failure --parallel "$(nproc)"
phase_done "Release tests"

# -O1 with line tables only (-g1): what AddressSanitizer's authors recommend, and half the
# compile time of -O2 -g; the reports still name file and line. Unity batches (MONOVBI_UNITY)
# parse the third-party headers once per batch instead of once per source.
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMONOVBI_SANITIZE=ON \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
      -DMONOVBI_BUILD_BENCHMARKS=OFF -DMONOVBI_UNITY=ON >/dev/null
cmake --build build-asan --parallel "$(nproc)"
phase_done "ASan/UBSan build"
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure --parallel "$(nproc)" -L fast
phase_done "ASan/UBSan tests"

# The input readers fuzzed for a short, bounded time (docs/reliability.md): any crash, hang,
# leak or uncaught exception fails. MONOVBI_FUZZ_SECONDS sets the time per target.
bash scripts/fuzz.sh "${MONOVBI_FUZZ_SECONDS:-40}"
phase_done "fuzzing (build and run)"
