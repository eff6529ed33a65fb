#!/bin/sh
# Real time on vcan0 (busybox ash in the VM): quv-plant and quv-fc on the wall clock, quv-cmd
# arming into track-setpoint and streaming a CSV of setpoints, then the failsafes a user meets:
# setpoints stop (hold the last one), the navigation state stops (thrusters stop), and quv-fc
# stopped by SIGTERM mid-flight sends a zero RawCommand on its way out. Then hil_params.sh.
# usage: hil_realtime.sh BIN_DIR CSV
set -u
B=$1; CSV=$2
fail() { echo "hil-realtime: FAILED: $*"; exit 1; }
"$B/quv-plant" --can vcan0 --scenario helix --duration 30 2>/tmp/plant.err &
plant=$!
"$B/quv-fc" --can vcan0 --status-every 0 --log /tmp/fc1.log 2>/tmp/fc.err &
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

# Every node beats at 1 Hz of wall time (DroneCAN tools call a node offline after 3 s). quv-cmd's
# NodeStatus (ID 0x1F015564: priority 31, type 341, node 100) as quv-fc heard it: consecutive
# uptimes of one quv-cmd process (the 3 s setpoint stream) at most 1.2 s apart.
beats() {  # $1 log, $2 CAN ID: prints "wall_time uptime" per NodeStatus
  awk -v id="$2" 'function h(s,  i, v) { v = 0; for (i = 1; i <= length(s); i++) v = v * 16 + index("0123456789ABCDEF", toupper(substr(s, i, 1))) - 1; return v }
    $3 ~ ("^" id "#") { d = substr($3, length(id) + 2); t = substr($1, 2, length($1) - 2)
      print t, h(substr(d, 1, 2)) + 256 * h(substr(d, 3, 2)) + 65536 * h(substr(d, 5, 2)) }' "$1"
}
beats /tmp/fc1.log 1F015564 | awk '{ if (n++ && $2 == up + 1) { pairs++; if ($1 - t > worst) worst = $1 - t } t = $1; up = $2 }
  END { printf "hil-realtime: quv-cmd NodeStatus: %d, %d one second apart, widest gap %.3f s\n", n, pairs, worst
        exit !(pairs >= 2 && worst <= 1.2) }' || fail "quv-cmd does not send NodeStatus at 1 Hz"

# quv-fc in lockstep with no plant: node time stands still, its NodeStatus (ID 0x1F01550A) still
# goes out every second until the lockstep timeout ends it.
"$B/quv-fc" --can vcan0 --lockstep --lockstep-timeout 4 --status-every 0 --log /tmp/fc3.log 2>/tmp/fc3.err
n=$(beats /tmp/fc3.log 1F01550A | wc -l)
echo "hil-realtime: quv-fc --lockstep without a plant sent $n NodeStatus in 4 s"
[ "$n" -ge 4 ] || fail "quv-fc in lockstep goes silent while node time stands still"

# SIGTERM while flying the helix: the last RawCommand (ID 0x0404060A: priority 4, type 1030, node
# 10) quv-fc sends is all zeros, the one before it is not.
"$B/quv-plant" --can vcan0 --scenario helix --duration 30 2>/tmp/plant2.err &
plant=$!
"$B/quv-fc" --can vcan0 --status-every 0 --log /tmp/fc2.log 2>/tmp/fc2.err &
fc=$!
"$B/quv-cmd" --can vcan0 --timeout 10 fly --trajectory helix || fail "fly"
sleep 1
kill $fc
wait $fc
kill $plant
wait $plant
last=$(grep ' 0404060A#' /tmp/fc2.log | tail -n 1 | sed 's/.*#//')
before=$(grep ' 0404060A#' /tmp/fc2.log | tail -n 2 | head -n 1 | sed 's/.*#//')
echo "hil-realtime: last RawCommands $before $last"
case "$last" in 00000000000000??) ;; *) fail "the last RawCommand after SIGTERM is $last, not zero" ;; esac
case "$before" in 00000000000000??) fail "the command before SIGTERM was already zero: nothing tested" ;; esac
echo "hil-realtime: ok"

# In the same VM: the parameters and the node services.
sh "$(dirname "$0")/hil_params.sh" "$B"
