#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (clang 14, ASan + UBSan, only the reader libraries)
# and runs each for a bounded time from its checked-in seed corpus. Fails on any crash, leak,
# sanitizer report or timeout. Whatever a run finds is left in build-fuzz/findings/TARGET/ (copy
# it into tests/fuzz/TARGET/corpus as a regression case once fixed).
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET (default 60)] [TARGET...]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${1:-60}
shift || true
build=${FILTERSYNTH_FUZZ_BUILD:-$here/build-fuzz}
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=(sdpa expression problem_yaml result_json deploy_csv)

if ! command -v clang++-14 >/dev/null; then
  echo "fuzz.sh: clang++-14 missing (apt-get install clang-14 libclang-rt-14-dev)" >&2
  exit 1
fi
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$here/tests/fuzz" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++-14 "${launcher[@]}" >/dev/null
cmake --build "$build" -j "$(nproc)" --target $(printf '%s_fuzzer ' "${targets[@]}") >/dev/null

status=0
for t in "${targets[@]}"; do
  corpus=$(mktemp -d)
  findings=$build/findings/$t
  rm -rf "$findings" && mkdir -p "$findings"
  cp "$here/tests/fuzz/$t/corpus/"* "$corpus/"
  log=$build/$t.log
  # -max_len: long enough for deep nesting; -timeout: a hang counts as a failure; new inputs go
  # to a scratch corpus, never into the checked-in one.
  if ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$build/${t}_fuzzer" -max_total_time="$seconds" -max_len=65536 -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$findings/" \
    "$corpus" "$here/tests/fuzz/$t/corpus" >"$log" 2>&1; then
    stats=$(grep -E '^stat::(number_of_executed_units|average_exec_per_sec)' "$log" |
      sed 's/stat:://' | tr '\n' ' ')
    cov=$(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$log" | tail -1)
    echo "fuzz $t: ok ($seconds s; $cov; $stats)"
  else
    echo "fuzz $t: FAILED, see $log; inputs in $findings" >&2
    grep -E 'ERROR|SUMMARY|runtime error|Test unit written' "$log" | head -5 >&2
    status=1
  fi
  rm -rf "$corpus"
done
exit $status
