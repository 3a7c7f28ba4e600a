#!/usr/bin/env bash
# The README's test command: set up, check the formatting, build everything with
# warnings as errors, run every test; then one clang++ AddressSanitizer +
# UndefinedBehaviorSanitizer build runs every unit test suite (core, dlp, quantum, envs,
# learners), and each libFuzzer target of the same build runs for ${PQRL_FUZZ_SECONDS:-30} s
# from its seed corpus (scripts/fuzz.sh).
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

# One clang++ build with ASan + UBSan serves both the unit tests and the fuzz targets
# (PQRL_FUZZ adds libFuzzer's coverage instrumentation to the same objects; the sanitizer
# runtime supplies the coverage hooks the test binaries need). -g1: line tables are enough
# for a sanitizer's stack trace, and full debug info doubles the compile and link time.
sanitizer_dir=${PQRL_FUZZ_BUILD_DIR:-build-asan}
echo "== sanitizer build (clang++, ASan + UBSan + libFuzzer instrumentation): unit tests and fuzz targets" >&2
# shellcheck disable=SC2086
cmake -S . -B "$sanitizer_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DPQRL_FUZZ=ON -DPQRL_WARNINGS_AS_ERRORS=ON \
  -DPQRL_BUILD_TESTS=ON -DPQRL_BUILD_EXAMPLES=OFF -DPQRL_BUILD_BENCHMARKS=OFF -DPQRL_BUILD_PYTHON=OFF \
  ${PQRL_CMAKE_ARGS:-} >/dev/null
cmake --build "$sanitizer_dir" -j "$jobs"
(cd "$sanitizer_dir" && ASAN_OPTIONS=detect_leaks=1 ctest --output-on-failure -j "$jobs" -L 'core|dlp|quantum|envs|learners')

echo "== fuzzing: every reader from its seed corpus (scripts/fuzz.sh, on the build above)" >&2
PQRL_FUZZ_BUILD_DIR="$sanitizer_dir" PQRL_FUZZ_KEEP_TESTS=ON bash scripts/fuzz.sh
