#!/usr/bin/env bash
# The README's test command: set up, check the formatting, build everything with
# warnings as errors, run every test; then an AddressSanitizer + UndefinedBehaviorSanitizer
# build runs every unit test suite (core, dlp, quantum, envs, learners); then each libFuzzer
# target runs for ${PQRL_FUZZ_SECONDS:-30} s from its seed corpus (scripts/fuzz.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=${PQRL_JOBS:-$(nproc)}

echo "== clang-format: every committed C++ file as .clang-format says" >&2
bash scripts/format.sh --check

# Debian's interpreter (the one python3-dev, pybind11-dev, python3-numpy and python3-pytest
# belong to), even when another python3 comes first on PATH.
python=${PQRL_PYTHON:-/usr/bin/python3}
PQRL_CMAKE_ARGS="-DPQRL_WARNINGS_AS_ERRORS=ON -DPQRL_BUILD_PYTHON=ON -DPython3_EXECUTABLE=$python ${PQRL_CMAKE_ARGS:-}" \
  bash scripts/build.sh
(cd build && ctest --output-on-failure -j "$jobs")

echo "== Python package (python/): pytest against the extension built above" >&2
# pytest exits 5 when it collects no test: that is a failure here, like any other non-zero code.
PYTHONPATH="$PWD/build/python" PQRL_CLI="$PWD/build/examples/pqrl" \
  "$python" -m pytest -q -p no:cacheprovider python/tests

echo "== sanitizer build (ASan + UBSan): every unit test suite" >&2
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPQRL_SANITIZE=ON -DPQRL_WARNINGS_AS_ERRORS=ON \
  -DPQRL_BUILD_EXAMPLES=OFF -DPQRL_BUILD_BENCHMARKS=OFF -DPQRL_BUILD_PYTHON=OFF ${PQRL_CMAKE_ARGS:-} >/dev/null
cmake --build build-asan -j "$jobs"
(cd build-asan && ASAN_OPTIONS=detect_leaks=1 ctest --output-on-failure -j "$jobs" -L 'core|dlp|quantum|envs|learners')

echo "== fuzzing: every reader from its seed corpus (scripts/fuzz.sh)" >&2
bash scripts/fuzz.sh
