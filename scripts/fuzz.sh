#!/usr/bin/env bash
# Fuzzes the input readers: builds the libFuzzer targets of fuzz/ with clang, ASan and UBSan
# in build-fuzz/, then runs each for SECONDS (default 40) from its seed corpus in
# fuzz/corpus/<target>/. Any crash, hang (> 10 s on one input), leak, uncaught exception or
# memory blow-up (> 2 GiB) fails, leaving the input in build-fuzz/findings/<target>/.
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]      e.g. scripts/fuzz.sh 3600 fuzz_scenario
#
# New inputs found are kept in build-fuzz/corpus/<target>/ (not in the repository) and
# reused by the next run. docs/reliability.md says how to fuzz longer.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-40}
shift || true
targets=("$@")
if ((${#targets[@]} == 0)); then
  targets=(fuzz_scenario fuzz_sweep fuzz_measured_history fuzz_peak_table fuzz_validation fuzz_profile
           fuzz_spectrum_table fuzz_foreign_history)
fi

bash scripts/setup.sh
cmake -S . -B build-fuzz -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
      -DCMAKE_BUILD_TYPE=Fuzz -DCMAKE_CXX_FLAGS_FUZZ="-O1 -g1" -DCMAKE_C_FLAGS_FUZZ="-O1 -g1" \
      -DMONOVBI_FUZZ=ON -DMONOVBI_BUILD_TESTS=OFF -DMONOVBI_BUILD_BENCHMARKS=OFF -DMONOVBI_MPI=OFF \
      -DMONOVBI_UNITY=ON >/dev/null
cmake --build build-fuzz --parallel "${MONOVBI_JOBS:-$(nproc)}" --target "${targets[@]}"

export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

# One target's run; its exit status is the verdict. Each libFuzzer process uses one core, so
# as many targets run at once as there are cores (MONOVBI_JOBS), each for the full time.
fuzz_one() {
  local target=$1 corpus=build-fuzz/corpus/$1 findings=build-fuzz/findings/$1
  mkdir -p "$corpus" "$findings"
  build-fuzz/fuzz/"$target" "$corpus" "fuzz/corpus/$target" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 -artifact_prefix="$findings/" \
    >"build-fuzz/$target.log" 2>&1
}
report() {  # target, exit status
  if (($2 != 0)); then
    echo "fuzz: $1 FAILED:" >&2
    tail -n 40 "build-fuzz/$1.log" >&2
    failed+=("$1")
  else
    echo -n "fuzz: $1: " >&2
    grep -E '^stat::number_of_executed_units|^Done' "build-fuzz/$1.log" | tr '\n' ' ' >&2; echo >&2
  fi
}
failed=()
parallel=${MONOVBI_JOBS:-$(nproc)}
for ((first = 0; first < ${#targets[@]}; first += parallel)); do
  batch=("${targets[@]:first:parallel}") pids=()
  echo "fuzz: ${batch[*]} for ${seconds} s" >&2
  for target in "${batch[@]}"; do fuzz_one "$target" & pids+=($!); done
  for i in "${!batch[@]}"; do
    status=0
    wait "${pids[$i]}" || status=$?
    report "${batch[$i]}" "$status"
  done
done
if ((${#failed[@]})); then
  echo "fuzz: FAILED: ${failed[*]} (inputs in build-fuzz/findings/)" >&2
  exit 1
fi
echo "fuzz: ${#targets[@]} targets, ${seconds} s each: no finding" >&2
