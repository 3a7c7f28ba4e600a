#!/usr/bin/env bash
# Peers measured side by side with pqrl, in one run on one machine (issue 16).
#
#   QULACS_SRC=/path/to/qulacs LIGHTNING_SRC=/path/to/pennylane-lightning \
#     bash examples/benchmarks/peers/run_peers.sh [extra Google Benchmark flags]
#
# Builds bench_quantum, then (for each source tree given and present) the peer's C++
# core from its public source with its own CMake, and runs the same layered circuits
# (examples/benchmarks/peers/circuits.hpp = bench_quantum's circuits) one after the
# other, so every figure comes from the same run. A peer whose variable is unset or
# whose folder is missing is skipped with a message. Nothing of the peers is vendored:
# their sources stay where the variables point, their builds in ${PEERS_BUILD_DIR}.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
build_dir="${PEERS_BUILD_DIR:-$root/build/peers}"
flags=("--benchmark_min_time=${MIN_TIME:-0.3}" "--benchmark_repetitions=${REPETITIONS:-3}"
       "--benchmark_report_aggregates_only=true")

cd "$root"
PQRL_JOBS="${PQRL_JOBS:-2}" bash scripts/build.sh --target bench_quantum >/dev/null

cmake_args=()
have_peer=0
for var in QULACS_SRC LIGHTNING_SRC; do
  dir="${!var:-}"
  if [[ -z "$dir" ]]; then
    echo "peers: $var is not set: skipping that peer" >&2
  elif [[ ! -d "$dir" ]]; then
    echo "peers: $var='$dir' is not a folder: skipping that peer" >&2
  else
    cmake_args+=("-D$var=$dir")
    have_peer=1
  fi
done
if [[ "$have_peer" == 1 ]]; then
  cmake -S "$here" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "${cmake_args[@]}" >/dev/null
fi

echo "== pqrl (bench_quantum)"
build/examples/bench_quantum "${flags[@]}" \
  --benchmark_filter='BM_StreamStatePerGate|BM_ForwardExpectation/(4|12|16|20)$|BM_FusedForwardExpectation/n:(4|12|16|20)/' "$@"
for peer in qulacs lightning; do
  var="$(echo "$peer" | tr a-z A-Z)_SRC"
  [[ " ${cmake_args[*]:-} " == *"-D$var="* ]] || continue
  echo "== $peer"
  if cmake --build "$build_dir" -j "${PQRL_JOBS:-2}" --target "bench_$peer" >/dev/null; then
    "$build_dir/bench_$peer" "${flags[@]}" "$@"
  else
    echo "peers: building $peer from ${!var} failed (see: cmake --build $build_dir --target bench_$peer)" >&2
  fi
done
