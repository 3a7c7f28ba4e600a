#!/usr/bin/env bash
# The README's main command: set up, build the pqrl command line, run the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh --target pqrl >/dev/null
pqrl=build/examples/pqrl
echo "== dlp demo: a 64-bit safe prime, its smallest generator, a discrete log and a label" >&2
p=$($pqrl prime --bits 64 --safe --seed 1)
g=$($pqrl generator --p "$p")
x=123456789
y=$($pqrl dlog --p "$p" --g "$g" --x "$x")
label=$($pqrl label --p "$p" --g "$g" --s 42 --x "$x")
echo "p = $p"
echo "g = $g"
echo "log_g($x) = $y"
echo "f_42($x) = $label"
