#!/usr/bin/env bash
# Configures and builds pqrl (Release) into ${PQRL_BUILD_DIR:-build}; extra arguments go to the build.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${PQRL_BUILD_DIR:-build}
jobs=${PQRL_JOBS:-$(nproc)}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build_dir" -j "$jobs" "$@"
