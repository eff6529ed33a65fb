#!/bin/sh
# The flight controller as a DroneCAN tool sees it, over vcan0 (busybox ash in the VM): quv-cmd
# info and nodes, a parameter read, set (taken disarmed, refused armed), listed, saved to quv-fc's
# --params file, kept across a RestartNode, and erased.
# usage: hil_params.sh BIN_DIR
set -u
B=$1
P=/tmp/fc-params.json
C="$B/quv-cmd --can vcan0 --timeout 5"
fail() { echo "hil-params: FAILED: $*"; exit 1; }
rm -f $P
"$B/quv-plant" --can vcan0 --scenario helix --duration 60 2>/tmp/pplant.err &
plant=$!
"$B/quv-fc" --can vcan0 --status-every 0 --params $P 2>/tmp/pfc.err &
fc=$!
$C info | tee /tmp/info
grep -q "^node 10: org.quv.fc$" /tmp/info || fail "info: no name"
grep -q "^software: 0\.1 commit [0-9a-f]\{8\}$" /tmp/info || fail "info: no version with its commit"
$C nodes | tee /tmp/nodes
grep -q "^10 .*ok .*org.quv.fc$" /tmp/nodes || fail "nodes: the flight controller is not listed healthy"
grep -q "^20 " /tmp/nodes || fail "nodes: the plant node is not listed"
$C param get controller.outer.k1 | tee /tmp/get
grep -q "^controller.outer.k1 = 4 (default 4, range \[0.01, 100\])$" /tmp/get || fail "param get"
$C param set controller.outer.k1 2.5 | grep -q "^controller.outer.k1 = 2.5$" || fail "param set while disarmed"
$C param set controller.outer.k1 1000 2>/tmp/err; rc=$?
[ $rc -eq 2 ] && grep -q "outside its range" /tmp/err || fail "an out-of-range set: status $rc"
n=$($C param list | grep -c "^[a-z]")
echo "hil-params: param list: $n lines"
[ "$n" -ge 50 ] || fail "param list lists $n"
$C arm --mode hold || fail "arm"
$C param set controller.outer.k2 1.5 2>/tmp/err; rc=$?
cat /tmp/err
[ $rc -eq 1 ] && grep -q "stays 3: the flight controller is hold (disarm first)" /tmp/err || fail "a set while armed: status $rc"
$C param save 2>/dev/null && fail "saved while armed"
$C disarm || fail "disarm"
$C param save | grep -q "parameters saved" || fail "param save"
grep -q '"controller.outer.k1": 2.5,' $P || fail "the file does not hold the set value"
$C restart | grep -q "restarting" || fail "restart"
wait $fc; rc=$?
[ $rc -eq 0 ] || fail "quv-fc exited $rc on a restart request"
"$B/quv-fc" --can vcan0 --status-every 0 --params $P 2>/tmp/pfc2.err &
fc=$!
$C param get controller.outer.k1 | grep -q "^controller.outer.k1 = 2.5 " || fail "the saved value is not back after the restart"
$C param erase | grep -q "erased" || fail "param erase"
[ ! -e $P ] || fail "erase left the file"
kill $fc; wait $fc
kill $plant; wait $plant
cat /tmp/pfc.err /tmp/pfc2.err
grep -q "parameters from $P" /tmp/pfc2.err || fail "the restarted quv-fc did not read the file"
echo "hil-params: ok"
