#!/usr/bin/env bash
# The main job, end to end: installs what is missing, builds, then runs the INS fine-alignment
# experiment of the paper's Section 4 (ADFT filter vs UKF on the four fault scenarios of Table 1
# and a fault-free run, Monte Carlo over SEEDS seeds) and the LMI quick-start.
# Usage: scripts/main.sh [OUT_DIR]        (SEEDS=20 by default)
# Results: OUT_DIR/ins_alignment/{tables.md,tables.json,criteria.txt,*.png,curves_*.csv},
#          OUT_DIR/quickstart.txt, OUT_DIR/deploy/{nav/InsAdftFilter.hpp,deploy,estimates.csv,summary.txt}
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-"$here/out"}
"$here/scripts/setup.sh" "$here/build"
mkdir -p "$out"
"$here/build/examples/lmi_quickstart" | tee "$out/quickstart.txt"
# The shipped design is examples/ins_alignment/tuned.yaml (issue 12: the H2 channel tuned to the
# simulator); tables.md shows the paper-literal design and both UKFs (paper tuning, tuned) beside it.
design="$here/examples/ins_alignment/tuned.yaml"
"$here/build/examples/ins_alignment" --out "$out/ins_alignment" --seeds "${SEEDS:-20}" --problem "$design"
# The design criteria of issue 12 (item 4), read back from tables.json.
python3 "$here/scripts/check_ins_criteria.py" "$out/ins_alignment/tables.json" | tee "$out/ins_alignment/criteria.txt"
# Shipping the filter: synthesise the same design, generate the header, and build and run a program
# that includes only that header (examples/deploy/main.cpp, compiled here against the header just
# generated, so the deployed filter is the one synthesised above) on a simulated measurement CSV.
mkdir -p "$out/deploy/nav"
"$here/build/cli/filtersynth" synth "$design" --json "$out/deploy/ins_result.json"
"$here/build/cli/filtersynth" codegen "$out/deploy/ins_result.json" --class InsAdftFilter --namespace nav --out "$out/deploy/nav"
"${CXX:-c++}" -std=c++17 -O2 -Wall -Wextra -I"$out/deploy" "$here/examples/deploy/main.cpp" -o "$out/deploy/deploy"
"$here/build/examples/ins_simulate" --scenario gyro_z --out "$out/deploy/measurements.csv"
"$out/deploy/deploy" "$out/deploy/measurements.csv" "$out/deploy/estimates.csv" | tee "$out/deploy/summary.txt"
echo "results in $out/ins_alignment (tables.md, tables.json, criteria.txt, plots) and $out/deploy (nav/InsAdftFilter.hpp, estimates.csv)"
