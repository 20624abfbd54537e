#!/usr/bin/env bash
# The main job, end to end: installs what is missing, builds, then runs the INS fine-alignment
# experiment of the paper's Section 4 (ADFT filter vs UKF on the four fault scenarios of Table 1
# and a fault-free run, Monte Carlo over SEEDS seeds) and the LMI quick-start.
# Usage: scripts/main.sh [OUT_DIR]        (SEEDS=20 by default)
# Results: OUT_DIR/ins_alignment/{tables.md,tables.json,*.png,curves_*.csv}, OUT_DIR/quickstart.txt,
#          OUT_DIR/deploy/{InsAdftFilter.hpp,estimates.csv,summary.txt}
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-"$here/out"}
"$here/scripts/setup.sh" "$here/build"
mkdir -p "$out"
"$here/build/examples/lmi_quickstart" | tee "$out/quickstart.txt"
"$here/build/examples/ins_alignment" --out "$out/ins_alignment" --seeds "${SEEDS:-20}"
# Shipping the filter: synthesise, generate the header, run it from a CSV in a program that
# includes only the generated header (examples/deploy, built against build/generated).
mkdir -p "$out/deploy"
"$here/build/cli/filtersynth" synth "$here/examples/ins_alignment/paper.yaml" --json "$out/deploy/ins_result.json"
"$here/build/cli/filtersynth" codegen "$out/deploy/ins_result.json" --class InsAdftFilter --namespace nav --out "$out/deploy"
"$here/build/examples/ins_simulate" --scenario gyro_z --out "$out/deploy/measurements.csv"
"$here/build/examples/deploy" "$out/deploy/measurements.csv" "$out/deploy/estimates.csv" | tee "$out/deploy/summary.txt"
echo "results in $out/ins_alignment (tables.md, tables.json, plots) and $out/deploy (InsAdftFilter.hpp, estimates.csv)"
