#!/usr/bin/env bash
# ctest `hil.local_realtime_start_on_arm`: the README's walkthrough without --lockstep, over the
# local bus: quv-plant --start-on-arm in real time starts when quv-cmd has armed the flight
# controller and flies the whole DURATION_S. (It used to wait for a quiet bus first, which a
# real-time flight controller, commanding every period, never gives: the run hung at t = 0.)
# usage: hil_realtime_local.sh BIN_DIR DURATION_S
set -uo pipefail
bin=$1; duration=$2
work=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; rm -rf "$work"' EXIT
bus="hil-rt-$$-$RANDOM"

timeout 60 "$bin/quv-plant" --can "local:$bus" --start-on-arm --scenario helix --duration "$duration" \
  --out "$work/run" 2>"$work/plant.err" &
plant=$!
pids+=($plant)
"$bin/quv-fc" --can "local:$bus" --status-every 0 2>"$work/fc.err" &
pids+=($!)
"$bin/quv-cmd" --can "local:$bus" --timeout 30 fly --trajectory helix
cmd_rc=$?
wait $plant
plant_rc=$?
cat "$work/plant.err"
fail() { echo "hil: FAILED: $*"; cat "$work/fc.err"; exit 1; }
[ $cmd_rc -eq 0 ] || fail "quv-cmd exit $cmd_rc"
[ $plant_rc -eq 0 ] || fail "quv-plant exit $plant_rc (124: still waiting when timeout stopped it)"
samples=$(($(wc -l <"$work/run/trajectory.csv") - 1))
want=$(awk -v d="$duration" 'BEGIN { printf "%d", d * 100 + 1 }')
[ "$samples" -eq "$want" ] || fail "$samples samples, not $want (one per 10 ms period)"
grep -q "esc_timeouts=0 .*fc_mode=3" "$work/plant.err" || fail "the flight controller was not tracking at the end, or the ESCs timed out"
echo "hil: $samples real-time samples, the flight controller tracking to the end: ok"
