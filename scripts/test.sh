#!/usr/bin/env bash
# Sets everything up and runs the whole test suite: every ctest label in the Release build,
# then the fast unit tests once more under AddressSanitizer and UBSan (build-asan/), then a
# short fuzzing run of the input readers (scripts/fuzz.sh, build-fuzz/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh -DMONOVBI_SLOW_TESTS=ON
ctest --test-dir build --output-on-failure --parallel "$(nproc)"

cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMONOVBI_SANITIZE=ON \
      -DMONOVBI_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-asan --parallel "$(nproc)"
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure --parallel "$(nproc)" -L fast

# The input readers fuzzed for a short, bounded time (docs/reliability.md): any crash, hang,
# leak or uncaught exception fails. MONOVBI_FUZZ_SECONDS sets the time per target.
bash scripts/fuzz.sh "${MONOVBI_FUZZ_SECONDS:-40}"
