#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (clang++, -fsanitize=fuzzer,address,undefined)
# into ${PQRL_FUZZ_BUILD_DIR:-build-fuzz} and runs each for ${PQRL_FUZZ_SECONDS:-30} s from
# its committed seed corpus tests/fuzz/corpus/<target>/ (new inputs go to a scratch copy,
# the committed corpus stays as it is). Any crash, sanitizer report, leak or timeout fails.
# libFuzzer's mutations follow -seed=${PQRL_FUZZ_SEED:-1}, so a CI run is reproducible; set
# PQRL_FUZZ_SEED=0 (libFuzzer: seed from the clock) to explore further.
# PQRL_FUZZ_KEEP_TESTS=ON keeps the unit tests in that build (scripts/test.sh runs them from
# the same sanitizer build); by default the fuzz build compiles the libraries and targets only.
# Arguments: target names (without fuzz_) to run only those.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${PQRL_FUZZ_BUILD_DIR:-build-fuzz}
seconds=${PQRL_FUZZ_SECONDS:-30}
seed=${PQRL_FUZZ_SEED:-1}
jobs=${PQRL_JOBS:-$(nproc)}
targets=("$@")
if ((${#targets[@]} == 0)); then
  targets=(bigint lists json model config trainer_config checkpoint)
fi

echo "== fuzz build (clang++, libFuzzer + ASan + UBSan)" >&2
# shellcheck disable=SC2086
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DPQRL_FUZZ=ON -DPQRL_BUILD_TESTS="${PQRL_FUZZ_KEEP_TESTS:-OFF}" -DPQRL_BUILD_EXAMPLES=OFF -DPQRL_BUILD_BENCHMARKS=OFF \
  ${PQRL_CMAKE_ARGS:-} >/dev/null
cmake --build "$build_dir" -j "$jobs" --target "${targets[@]/#/fuzz_}"

scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
status=0
for t in "${targets[@]}"; do
  echo "== fuzz_$t: ${seconds} s" >&2
  mkdir -p "$scratch/$t/corpus" "$scratch/$t/artifacts"
  cp tests/fuzz/corpus/"$t"/* "$scratch/$t/corpus/"
  if ! ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$build_dir/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -seed="$seed" -timeout=10 -rss_limit_mb=2048 \
    -max_len=8192 -print_final_stats=1 -artifact_prefix="$scratch/$t/artifacts/" \
    "$scratch/$t/corpus" >"$scratch/$t/log" 2>&1; then
    status=1
    echo "fuzz_$t FAILED; the end of its log:" >&2
    tail -n 60 "$scratch/$t/log" >&2
    for f in "$scratch/$t/artifacts"/*; do
      [[ -e $f ]] || continue
      echo "input $(basename "$f") (base64): $(base64 -w0 "$f" | head -c 2000)" >&2
    done
  else
    grep -E "stat::number_of_executed_units|Done [0-9]+ runs" "$scratch/$t/log" | tail -n 1 >&2 || true
  fi
done
exit $status
