#!/bin/sh
# Faults over real SocketCAN vcan0 (busybox ash in the VM), real time: an ESC that drops out
# mid-helix stops the flight (failsafe-esc), and a node flooding the bus with lowest-priority
# frames of an unused type changes nothing the flight needs. The loopback-bus versions with
# figures are tests/faults.
# usage: hil_faults.sh BIN_DIR
set -u
B=$1
fail() { echo "hil-faults: FAILED: $*"; exit 1; }

# ESC 2 drops out at 6 s of the plant's time (its motor stops, its Status ends).
"$B/quv-plant" --can vcan0 --scenario helix --duration 10 --esc-dropout 2@6 2>/tmp/p1.err &
plant=$!
"$B/quv-fc" --can vcan0 --status-every 0 2>/tmp/f1.err &
fc=$!
"$B/quv-cmd" --can vcan0 --timeout 10 fly --trajectory helix || fail "fly"
wait $plant
"$B/quv-cmd" --can vcan0 status | tee /tmp/s1
kill $fc
wait $fc
cat /tmp/p1.err /tmp/f1.err
grep -q "ESC 2 drops out" /tmp/p1.err || fail "the plant did not inject the dropout"
grep -q "mode=failsafe-esc" /tmp/s1 || fail "no ESC failsafe after ESC 2 dropped out"
grep -q "esc_failsafes=1 " /tmp/f1.err || fail "quv-fc did not count one ESC failsafe"

# A flood of 2,000 frames/s beside the helix: still tracking, every flood frame dropped by type.
"$B/quv-plant" --can vcan0 --scenario helix --duration 10 2>/tmp/p2.err &
plant=$!
"$B/quv-fc" --can vcan0 --status-every 0 2>/tmp/f2.err &
fc=$!
"$B/quv-cmd" --can vcan0 --timeout 10 fly --trajectory helix || fail "fly (flood)"
"$B/quv-can-flood" --can vcan0 --rate 2000 --duration 6 2>/tmp/flood.err
"$B/quv-cmd" --can vcan0 status | tee /tmp/s2
wait $plant
kill $fc
wait $fc
cat /tmp/flood.err /tmp/p2.err /tmp/f2.err
grep -q "mode=track-builtin" /tmp/s2 || fail "the flood disturbed the flight"
grep -q " failsafes=0 " /tmp/f2.err || fail "a failsafe during the flood"
flood=$(sed -n 's/.*unknown_data_type=\([0-9]*\).*/\1/p' /tmp/f2.err | tail -n 1)
echo "hil-faults: quv-fc dropped ${flood:-0} frames of the unknown type"
[ "${flood:-0}" -ge 10000 ] || fail "the flood did not reach quv-fc"
echo "hil-faults: ok"
