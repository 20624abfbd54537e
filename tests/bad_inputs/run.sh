#!/usr/bin/env bash
# The bad-input corpus (issue 13): every case must end with exit status 2, exactly one line on
# stderr that matches the case's pattern (by default: it names the input file), no crash, no
# hang, at most 1 GB of memory, and nothing written or changed in the case's directory.
#
# Usage: tests/bad_inputs/run.sh FILTERSYNTH DEPLOY [CORPUS_DIR] [FILTER]
#   FILTERSYNTH, DEPLOY: the executables; "-" for DEPLOY skips the deploy folder.
#   FILTER: run only the cases whose id (folder/name#k) contains this string.
#
# Layout (a new reader gets its cases by dropping files into a folder):
#   CORPUS_DIR/_good/             valid inputs, copied into every case's directory
#   CORPUS_DIR/<folder>/commands  one command template per line; every input file of the folder
#                                 runs under every template
#   CORPUS_DIR/<folder>/cases     optional manifest, one case per line:
#                                   NAME :: ARGS :: REGEX [:: SETUP]
#                                 NAME: an input file of the folder, or "-" for none; ARGS: a
#                                 command template (empty: the folder's templates); REGEX: an
#                                 extended regular expression the stderr line must match (empty:
#                                 the input's file name); SETUP: shell run in the case directory
#                                 before the command (symlinks, FIFOs, ...).
#   Any other file of the folder is an input case with the defaults.
# Templates: the first word is `filtersynth` or `deploy`; {in} is the input's file name. Commands
# run in a fresh directory holding the input and the _good files (good.yaml, good.dat-s,
# good.json, good.csv), so every output lands where the check can see it.
set -uo pipefail

cli=$1
deploy=$2
corpus=${3:-$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)}
filter=${4:-}
hang_limit=${FILTERSYNTH_BAD_INPUT_TIMEOUT:-30}
slow_limit=2
memory_limit_kb=$((1024 * 1024))

work=$(mktemp -d "${TMPDIR:-/tmp}/filtersynth_bad_inputs.XXXXXX")
trap 'chmod -R u+rwx "$work" 2>/dev/null; rm -rf "$work"' EXIT

total=0 failed=0 crashes=0 hangs=0 exit0=0 written=0 slow=0 bigmem=0 badmsg=0
failures=()

# Name, type, mode, size, link target and content hash of everything under $1.
snapshot() {
  (cd "$1" && find . -mindepth 1 -printf '%P %y %m %s %l\n' | sort && find . -type f -exec md5sum {} + | sort -k2)
}

run_case() {
  local id=$1 folder=$2 name=$3 template=$4 regex=$5 setup=$6
  [[ -n "$filter" && "$id" != *"$filter"* ]] && return
  # Templates are checked-in text: shell quoting in them ('a b', '') is honoured.
  local words
  eval "words=(${template//\{in\}/$name})"
  case "${words[0]}" in
    filtersynth) words[0]=$cli ;;
    deploy)
      [[ "$deploy" == "-" ]] && return
      words[0]=$deploy
      ;;
    *)
      echo "bad_inputs: $id: a template must start with filtersynth or deploy: $template" >&2
      exit 1
      ;;
  esac
  total=$((total + 1))
  local dir=$work/case$total
  mkdir -p "$dir"
  cp -R "$corpus/_good/." "$dir/"
  [[ "$name" != "-" && -e "$corpus/$folder/$name" ]] && cp -P "$corpus/$folder/$name" "$dir/$name"
  if [[ -n "$setup" ]]; then
    (cd "$dir" && set +o pipefail && eval "$setup") || {
      echo "bad_inputs: $id: setup failed: $setup" >&2
      exit 1
    }
  fi
  [[ -z "$regex" ]] && regex=$(printf '%s' "$name" | sed 's/[][\.*^$()+?{}|]/\\&/g')
  local before after
  before=$(snapshot "$dir")
  local start end rc
  start=$(date +%s%N)
  (cd "$dir" && exec /usr/bin/time -f '%M' -o "$work/mem" timeout -s KILL "$hang_limit" "${words[@]}" \
    </dev/null >"$work/out" 2>"$work/err")
  rc=$?
  end=$(date +%s%N)
  after=$(snapshot "$dir")
  # /usr/bin/time reports "Command exited with non-zero status N" before the figure.
  local mem
  mem=$(tail -n 1 "$work/mem" 2>/dev/null)
  [[ "$mem" =~ ^[0-9]+$ ]] || mem=0
  local ms=$(((end - start) / 1000000))
  local problems=()
  local lines
  lines=$(grep -c '' "$work/err")
  if ((rc == 137)); then
    hangs=$((hangs + 1)) problems+=("killed after ${hang_limit} s (hang)")
  elif ((rc > 128)) || grep -q -E 'AddressSanitizer|runtime error:|terminate called|Segmentation' "$work/err"; then
    crashes=$((crashes + 1)) problems+=("crash (exit $rc)")
  elif ((rc == 0)); then
    exit0=$((exit0 + 1)) problems+=("exit 0 on bad input")
  elif ((rc != 2)); then
    problems+=("exit $rc, 2 expected")
  fi
  if [[ "$before" != "$after" ]]; then
    written=$((written + 1)) problems+=("files written or changed: $(diff <(echo "$before") <(echo "$after") | grep '^[<>]' | head -3 | tr '\n' ' ')")
  fi
  if ((rc != 137)); then
    if [[ "$lines" != 1 ]]; then
      badmsg=$((badmsg + 1)) problems+=("$lines lines on stderr, 1 expected")
    elif ! grep -q -E -- "$regex" "$work/err"; then
      badmsg=$((badmsg + 1)) problems+=("stderr does not match /$regex/")
    elif (($(wc -c <"$work/err") > 600)); then
      badmsg=$((badmsg + 1)) problems+=("message longer than 600 characters")
    fi
  fi
  if ((mem > memory_limit_kb)); then
    bigmem=$((bigmem + 1)) problems+=("${mem} kB of memory")
  fi
  if ((ms > slow_limit * 1000)); then slow=$((slow + 1)); fi
  if ((${#problems[@]})); then
    failed=$((failed + 1))
    failures+=("$id: ${problems[*]} [$(printf '%s ' "${words[@]:1}")] stderr: $(head -c 300 "$work/err" | tr '\n' '|')")
  fi
  [[ -n "${FILTERSYNTH_BAD_INPUT_VERBOSE:-}" ]] &&
    printf '%-50s rc %3d %6d ms %7d kB %s\n' "$id" "$rc" "$ms" "$mem" "$(head -c 160 "$work/err" | tr '\n' '|')"
  chmod -R u+rwx "$dir" 2>/dev/null
  rm -rf "$dir"
}

for folder_path in "$corpus"/*/; do
  folder=$(basename "$folder_path")
  [[ "$folder" == _* ]] && continue
  templates=()
  if [[ -f "$folder_path/commands" ]]; then
    while IFS= read -r line; do
      [[ -z "$line" || "$line" == \#* ]] && continue
      templates+=("$line")
    done <"$folder_path/commands"
  fi
  declare -A listed=()
  if [[ -f "$folder_path/cases" ]]; then
    k=0
    while IFS= read -r line; do
      [[ -z "$line" || "$line" == \#* ]] && continue
      k=$((k + 1))
      rest=$line
      # An empty field is " :: :: " (or a final " ::"): mark it so that the split below sees it.
      [[ "$rest" == *" ::" ]] && rest="$rest @EMPTY@"
      while [[ "$rest" == *" :: :: "* ]]; do rest=${rest/ :: :: / :: @EMPTY@ :: }; done
      name=${rest%% :: *}
      rest=${rest#* :: }
      args=${rest%% :: *}
      rest=${rest#* :: }
      regex=${rest%% :: *}
      setup=""
      [[ "$rest" == *" :: "* ]] && setup=${rest#* :: }
      [[ "$args" == @EMPTY@ ]] && args=""
      [[ "$regex" == @EMPTY@ ]] && regex=""
      [[ "$setup" == @EMPTY@ ]] && setup=""
      name=$(echo "$name" | xargs) args=$(echo "$args" | sed 's/^ *//;s/ *$//')
      listed[$name]=1
      if [[ -n "$args" ]]; then
        run_case "$folder/$name#$k" "$folder" "$name" "$args" "$regex" "$setup"
      else
        t=0
        for template in "${templates[@]}"; do
          t=$((t + 1))
          run_case "$folder/$name#$k.$t" "$folder" "$name" "$template" "$regex" "$setup"
        done
      fi
    done <"$folder_path/cases"
  fi
  for file in "$folder_path"*; do
    name=$(basename "$file")
    [[ "$name" == commands || "$name" == cases || -n "${listed[$name]:-}" ]] && continue
    t=0
    for template in "${templates[@]}"; do
      t=$((t + 1))
      run_case "$folder/$name#$t" "$folder" "$name" "$template" "" ""
    done
  done
  unset listed
done

echo "bad inputs: $total cases, $failed failed; crashes $crashes, hangs $hangs, exit 0 $exit0," \
  "files written $written, bad messages $badmsg, over 1 GB $bigmem, over ${slow_limit} s $slow"
for f in "${failures[@]}"; do echo "FAIL $f"; done
((total > 0 && failed == 0))
