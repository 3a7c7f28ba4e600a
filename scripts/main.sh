#!/usr/bin/env bash
# The README's main command: set up, build the pqrl command line, run the main job —
# the separation experiment with its embedded default config (about two minutes on
# 2 cores) — then plot it. Finished cells are reused when run again (delete
# results/separation to start afresh).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh --target pqrl >/dev/null
pqrl=build/examples/pqrl
out=results/separation
jobs=${PQRL_JOBS:-$(nproc)}
echo "== pqrl separation (default config, --jobs $jobs): quantum DLP agents vs classical baselines" >&2
$pqrl separation --out "$out" --jobs "$jobs"
plot=$(/usr/bin/python3 examples/plot_separation.py "$out")
echo
echo "table: $out/table.txt (also above); every run: $out/results.csv, $out/results.json; summary: $out/summary.csv"
echo "plot:  $plot"
