#!/usr/bin/env bash
# Applies .clang-format to every committed C++ file; with --check, changes nothing and
# fails (listing the files) when any file differs from its formatted self.
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.cpp' '*.hpp')
if [[ ${1:-} == --check ]]; then
  if ! clang-format --dry-run -Werror "${files[@]}" 2>/tmp/pqrl-format.$$; then
    grep -o '^[^:]*:[0-9]*:[0-9]*: error' /tmp/pqrl-format.$$ | cut -d: -f1 | sort -u | sed 's/^/not formatted: /' >&2
    rm -f /tmp/pqrl-format.$$
    echo "run: bash scripts/format.sh" >&2
    exit 1
  fi
  rm -f /tmp/pqrl-format.$$
else
  clang-format -i "${files[@]}"
fi
