#!/usr/bin/env bash
# quv-sim campaign as a batch system would use it: the same campaign.json, byte for byte, with one
# job, with two, and as two shards (run apart, as on two machines) merged; summary.md likewise.
set -u
sim=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
check() {  # check "<what>" <command...>: the command must succeed (its output goes to $work/log)
  local what=$1
  shift
  if "$@" >>"$work/log" 2>&1; then echo "ok: $what"; else echo "FAIL: $what"; cat "$work/log"; failures=$((failures + 1)); fi
}
args=(campaign --runs 5 --duration 30 --steady-from 10 --seed 3 --no-plots)
check "one job" "$sim" "${args[@]}" --jobs 1 --out "$work/j1"
check "two jobs" "$sim" "${args[@]}" --jobs 2 --out "$work/j2"
check "shard 1/2" "$sim" "${args[@]}" --shard 1/2 --out "$work/s1"
check "shard 2/2" "$sim" "${args[@]}" --shard 2/2 --out "$work/s2"
check "merge" "$sim" campaign-merge "$work/s2" "$work/s1" --out "$work/merged" --no-plots
check "jobs 2 = jobs 1" cmp "$work/j1/campaign.json" "$work/j2/campaign.json"
check "merged = jobs 1" cmp "$work/j1/campaign.json" "$work/merged/campaign.json"
check "merged summary = jobs 1" cmp "$work/j1/summary.md" "$work/merged/summary.md"
check "5 runs in the file" test "$(grep -c '"index":' "$work/j1/campaign.json")" -eq 5
check "a progress line ends with all 10 flights" grep -q "10 of 10 flights done" "$work/log"
check "the summary has both controllers" grep -q "| BSC | worst axis |" "$work/j1/summary.md"
if [ "$failures" -ne 0 ]; then
  echo "$failures campaign check(s) failed"
  exit 1
fi
