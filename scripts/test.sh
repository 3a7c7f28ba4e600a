#!/usr/bin/env bash
# The README's test command: set up, build everything, run every test; then an
# AddressSanitizer + UndefinedBehaviorSanitizer build runs the dlp tests.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=${PQRL_JOBS:-$(nproc)}
bash scripts/build.sh
(cd build && ctest --output-on-failure -j "$jobs")

echo "== sanitizer build (ASan + UBSan): dlp tests" >&2
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPQRL_SANITIZE=ON \
  -DPQRL_BUILD_EXAMPLES=OFF -DPQRL_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-asan -j "$jobs" --target pqrl_dlp_tests
(cd build-asan && ASAN_OPTIONS=detect_leaks=1 ctest --output-on-failure -j "$jobs" -L dlp)
