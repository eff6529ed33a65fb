#!/usr/bin/env bash
# Runs the libFuzzer targets of tests/fuzz (preset fuzz) on their seed corpora.
#
#   tools/fuzz.sh --smoke            every target for 7 s on a copy of its corpus (CI: about a minute)
#   tools/fuzz.sh --long SECONDS     every target for SECONDS, two at a time, keeping what it
#                                    finds in build/fuzz/long/corpus/<target> across runs
#   options: --targets "a b"  only these (names without fuzz_), --no-build (use build/fuzz as is)
#
# Configures and builds the preset first (incremental). One line per target: executions, the
# corpus before and after, findings (crash-, leak-, timeout-, oom- inputs, kept in the run's
# findings folder with libFuzzer's log). Exit status 1 when any target found anything, 2 on bad usage.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$repo/build/fuzz"
all_targets="dronecan_receive dronecan_messages dronecan_services fc_node candump slcan params_json csv"

usage() { echo "usage: tools/fuzz.sh --smoke | --long SECONDS [--targets \"names\"] [--no-build]" >&2; exit 2; }

mode="" seconds="" targets="$all_targets" do_build=1
while [ $# -gt 0 ]; do
  case "$1" in
    --smoke) mode=smoke; seconds=7; shift ;;
    --long) mode=long; [ $# -ge 2 ] || usage; seconds="$2"; shift 2 ;;
    --targets) [ $# -ge 2 ] || usage; targets="$2"; shift 2 ;;
    --no-build) do_build=0; shift ;;
    *) usage ;;
  esac
done
[ -n "$mode" ] || usage
[[ "$seconds" =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: SECONDS must be a positive whole number, got '$seconds'" >&2; exit 2; }
for t in $targets; do
  [[ " $all_targets " == *" $t "* ]] || { echo "fuzz.sh: unknown target '$t' (known: $all_targets)" >&2; exit 2; }
done

if [ "$do_build" = 1 ]; then
  (cd "$repo" && cmake --preset fuzz >/dev/null && cmake --build --preset fuzz >/dev/null) ||
    { echo "fuzz.sh: the fuzz build failed (cmake --preset fuzz && cmake --build --preset fuzz)" >&2; exit 1; }
fi

# The smoke run starts from the repo's corpus every time; the long run keeps growing its own.
run_dir="$build/$mode"
if [ "$mode" = smoke ]; then rm -rf "$run_dir"; fi
mkdir -p "$run_dir"

# A finding must fail the run at once; leaks count (detect_leaks is libFuzzer's default with ASan).
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1"

run_target() {
  local t="$1" bin="$build/bin/fuzz_$1"
  local corpus="$run_dir/corpus/$t" findings="$run_dir/findings/$t" log="$run_dir/$t.log"
  [ -x "$bin" ] || { echo "$t: no $bin (build the fuzz preset)"; return 1; }
  mkdir -p "$corpus" "$findings"
  [ -d "$repo/tests/fuzz/corpus/$t" ] && cp -n "$repo/tests/fuzz/corpus/$t"/* "$corpus"/ 2>/dev/null || true
  local before; before=$(find "$corpus" -type f | wc -l)
  local rc=0
  "$bin" -max_total_time="$seconds" -timeout=10 -print_final_stats=1 -artifact_prefix="$findings/" \
    "$corpus" >"$log" 2>&1 || rc=$?
  local runs after found
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  after=$(find "$corpus" -type f | wc -l)
  found=$(find "$findings" -type f | wc -l)
  printf '%-18s %10s executions in %ss, corpus %s -> %s inputs, %s findings%s\n' "$t" "${runs:-?}" "$seconds" \
    "$before" "$after" "$found" "$([ "$found" -gt 0 ] || [ "$rc" -ne 0 ] && echo " (exit $rc; log $log)")"
  [ "$found" -eq 0 ] && [ "$rc" -eq 0 ]
}

failed=0
if [ "$mode" = smoke ]; then
  for t in $targets; do run_target "$t" || failed=1; done
else
  # Two at a time: the machine has two cores.
  pids=() names=()
  for t in $targets; do
    run_target "$t" & pids+=($!) names+=("$t")
    if [ ${#pids[@]} -ge 2 ]; then wait "${pids[0]}" || failed=1; pids=("${pids[@]:1}"); fi
  done
  for p in "${pids[@]}"; do wait "$p" || failed=1; done
fi

if [ "$failed" = 1 ]; then
  echo "fuzz.sh: findings (or a target that did not run); inputs in $run_dir/findings, logs in $run_dir/*.log" >&2
  exit 1
fi
echo "fuzz.sh: $mode run clean ($(echo $targets | wc -w) targets)"
