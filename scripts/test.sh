#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds, runs every test (Release build), then
# rebuilds with AddressSanitizer + UndefinedBehaviorSanitizer and runs the tests again (the
# long-running solver comparisons are labelled "slow" and skipped under the sanitizers).
# Usage: scripts/test.sh [--no-sanitizers]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
jobs=$(nproc)

"$here/scripts/setup.sh" "$here/build"
"$here/scripts/check_format.sh"
ctest --test-dir "$here/build" --output-on-failure -j "$jobs"
# libFuzzer targets of the readers (tests/fuzz), about a minute each.
"$here/scripts/fuzz.sh" 60

if [ "${1:-}" != "--no-sanitizers" ]; then
  FILTERSYNTH_BUILD_TYPE=Debug "$here/scripts/setup.sh" "$here/build-asan" \
    -DFILTERSYNTH_SANITIZE=ON -DFILTERSYNTH_BUILD_BENCHMARKS=OFF
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$here/build-asan" --output-on-failure -j "$jobs" -LE slow
fi
