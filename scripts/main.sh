#!/usr/bin/env bash
# The main job, end to end: installs what is missing, builds, then runs the LMI quick-start and
# the SDP benchmark against CSDP, SDPA and DSDP on Theorem-1-shaped LMIs.
# Usage: scripts/main.sh [OUT_DIR]      (SIZES=4,8,16,24,32 selects the augmented state sizes)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-"$here/out"}
"$here/scripts/setup.sh" "$here/build"
mkdir -p "$out"
"$here/build/examples/lmi_quickstart" | tee "$out/quickstart.txt"
"$here/build/benchmarks/sdp_benchmark" --sizes "${SIZES:-4,8,16}" --time-limit 300 --out "$out/sdpa" | tee "$out/benchmark.txt"
echo "results in $out"
