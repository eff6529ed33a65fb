#!/bin/sh
# Real time on vcan0 (busybox ash in the VM): quv-plant and quv-fc on the wall clock, quv-cmd
# arming into track-setpoint and streaming a CSV of setpoints, then the failsafes a user meets:
# setpoints stop (hold the last one), the navigation state stops (thrusters stop).
# usage: hil_realtime.sh BIN_DIR CSV
set -u
B=$1; CSV=$2
fail() { echo "hil-realtime: FAILED: $*"; exit 1; }
"$B/quv-plant" --can vcan0 --scenario helix --duration 30 2>/tmp/plant.err &
plant=$!
"$B/quv-fc" --can vcan0 --status-every 0 2>/tmp/fc.err &
fc=$!
"$B/quv-cmd" --can vcan0 --timeout 10 arm --mode setpoint || fail "arm"
"$B/quv-cmd" --can vcan0 setpoints --csv "$CSV" || fail "setpoints"
sleep 1
"$B/quv-cmd" --can vcan0 status | tee /tmp/status1
grep -q "mode=track-setpoint" /tmp/status1 || fail "not tracking setpoints"
grep -q "holding=1" /tmp/status1 || fail "not holding the last setpoint after the stream stopped"
kill $plant
wait $plant
sleep 1
"$B/quv-cmd" --can vcan0 status | tee /tmp/status2
grep -q "mode=failsafe-nav" /tmp/status2 || fail "no failsafe when the navigation state stopped"
"$B/quv-cmd" --can vcan0 --timeout 5 arm --mode hold && fail "armed without a navigation state"
"$B/quv-cmd" --can vcan0 disarm || fail "disarm"
kill $fc
wait $fc
cat /tmp/fc.err
grep -q "setpoints=151 " /tmp/fc.err || fail "quv-fc did not take all 151 setpoints"
grep -q "arm_without_fresh_nav=" /tmp/fc.err || fail "the refused arm is not counted"
echo "hil-realtime: ok"
