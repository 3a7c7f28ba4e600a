#!/usr/bin/env bash
# Peers measured side by side with pqrl, in one run on one machine (issue 16).
#
#   QULACS_SRC=/path/to/qulacs LIGHTNING_SRC=/path/to/pennylane-lightning \
#     bash examples/benchmarks/peers/run_peers.sh [extra Google Benchmark flags]
#
# Builds bench_quantum, then (for each source tree given and present) the peer's C++
# core from its public source (peers/CMakeLists.txt compiles the sources their own CMake
# compiles, with the same flags), and runs the same layered circuits
# (examples/benchmarks/peers/circuits.hpp = bench_quantum's circuits) one after the
# other, so every figure comes from the same run; `uptime` before and after each block
# records the machine's load. One core: OMP_NUM_THREADS=1 for the peers (both use
# OpenMP), threads:1 for pqrl; then the 20-qubit figures with two threads each.
# A peer whose variable is unset or whose folder is missing is skipped with a message.
# Nothing of the peers is vendored: their sources stay where the variables point, their
# builds in ${PEERS_BUILD_DIR}.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
build_dir="${PEERS_BUILD_DIR:-$root/build/peers}"
flags=("--benchmark_min_time=${MIN_TIME:-0.3}" "--benchmark_repetitions=${REPETITIONS:-3}"
       "--benchmark_report_aggregates_only=true")
jobs="${PQRL_JOBS:-2}"

cd "$root"
PQRL_JOBS="$jobs" bash scripts/build.sh --target bench_quantum >/dev/null

cmake_args=()
peers=()
for var in QULACS_SRC LIGHTNING_SRC; do
  dir="${!var:-}"
  if [[ -z "$dir" ]]; then
    echo "peers: $var is not set: skipping that peer" >&2
  elif [[ ! -d "$dir" ]]; then
    echo "peers: $var='$dir' is not a folder: skipping that peer" >&2
  else
    cmake_args+=("-D$var=$dir")
    peer="$(echo "${var%_SRC}" | tr A-Z a-z)"
    peers+=("$peer")
  fi
done
built=()
if [[ ${#peers[@]} -gt 0 ]]; then
  cmake -S "$here" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "${cmake_args[@]}" >/dev/null
  for peer in "${peers[@]}"; do
    if cmake --build "$build_dir" -j "$jobs" --target "bench_$peer" >/dev/null; then
      built+=("$peer")
    else
      echo "peers: building $peer failed (see: cmake --build $build_dir --target bench_$peer)" >&2
    fi
  done
fi

load() { echo "-- load: $(uptime | sed 's/.*load average/load average/')"; }

echo "== pqrl (bench_quantum), one core"
load
build/examples/bench_quantum "${flags[@]}" \
  --benchmark_filter='BM_StreamStatePerGate(At)?/|BM_ForwardExpectation/(4|16|20)$|BM_ForwardAdjointGradient/(4|16)$|BM_PolicyGradLogProb$|BM_FusedForwardExpectation/n:(12|16|20)/k:2/threads:1|BM_EulerForwardExpectation/n:(4|12|16|20)/k:2/threads:1|BM_EulerForwardExpectationSingle/n:(12|16|20)/k:2/threads:1|BM_EulerAdjointGradient/n:(12|16|20)/k:2/threads:1|BM_FusedAdjointGradient/n:(12|16|20)/k:2/threads:1|BM_(Batch|Single)(ForwardExpectations?|AdjointGradients?)/|BM_PolicyGradLogProbAt/' "$@"
load
for peer in "${built[@]}"; do
  echo "== $peer, one core (OMP_NUM_THREADS=1)"
  load
  OMP_NUM_THREADS=1 "$build_dir/bench_$peer" "${flags[@]}" "$@"
  load
done

echo "== 20 qubits, two threads"
load
build/examples/bench_quantum "${flags[@]}" \
  --benchmark_filter='BM_StreamStatePerGate/20|BM_EulerForwardExpectation(Single)?/n:20/k:2/threads:(1|2)|BM_EulerAdjointGradient/n:20/k:2/threads:(1|2)' "$@"
for peer in "${built[@]}"; do
  OMP_NUM_THREADS=2 "$build_dir/bench_$peer" "${flags[@]}" --benchmark_filter='/(n:)?20(/|$)' "$@"
done
load
