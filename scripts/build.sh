#!/usr/bin/env bash
# Configures and builds pqrl (Release) into ${PQRL_BUILD_DIR:-build}; extra arguments go to
# the build, extra CMake arguments come from ${PQRL_CMAKE_ARGS} (e.g.
# -DCMAKE_CXX_COMPILER_LAUNCHER=ccache for repeated local builds).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${PQRL_BUILD_DIR:-build}
jobs=${PQRL_JOBS:-$(nproc)}
# shellcheck disable=SC2086
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release ${PQRL_CMAKE_ARGS:-} >/dev/null
cmake --build "$build_dir" -j "$jobs" "$@"
