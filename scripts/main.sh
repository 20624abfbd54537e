#!/usr/bin/env bash
# The main job, end to end: installs what is missing, builds, then runs the LMI quick-start and
# the SDP benchmark against CSDP, SDPA and DSDP (Theorem-1-shaped LMIs, n = 4..16 by default).
# Usage: scripts/main.sh [OUT_DIR] [--sizes 4,8,16,24,32]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-"$here/out"}
shift || true
sizes=${2:-4,8,16}
[ "${1:-}" = "--sizes" ] && sizes=$2
"$here/scripts/setup.sh" "$here/build"
mkdir -p "$out"
"$here/build/examples/lmi_quickstart" | tee "$out/quickstart.txt"
"$here/build/benchmarks/sdp_benchmark" --sizes "$sizes" --time-limit 300 --out "$out/sdpa" | tee "$out/benchmark.txt"
echo "results in $out"
