#!/usr/bin/env bash
# ctest `hil.helix_lockstep_local`: host-in-the-loop as three processes over the local bus
# (--can local:NAME, hal/local_bus), no kernel CAN and no VM. The same run as hil.helix_lockstep
# (hil_run.sh, hil-compare at the same tolerances), then two more checks:
#  - byte for byte the trajectory of the in-process loopback rig (hil-rig-trajectory), which
#    test_bus_in_the_loop and the VM run over SocketCAN match: the transport adds nothing;
#  - the independent DroneCAN decoder over both bus logs, and the bus folder gone afterwards.
# usage: hil_local.sh BIN_DIR SOURCE_DIR SCENARIO DURATION_S TOL_WHOLE_M TOL_AFTER_100S_M
set -euo pipefail
bin=$1; src=$2; scenario=$3; duration=$4; tol=$5; tol_steady=$6
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# One bus per run: parallel ctest runs (other build trees, other users' shells) never meet.
bus="hil-$$-$RANDOM"

start=$(date +%s%N)
set +e
sh "$src/tests/hil/hil_run.sh" "$bin" "$work" "$scenario" "$duration" "$tol" "$tol_steady" 0 "local:$bus" >"$work/run.txt"
rc=$?
set -e
end=$(date +%s%N)
grep -v '^----- ' "$work/run.txt"
[ "$rc" -eq 0 ] || { echo "hil: the run failed (exit $rc)"; exit 1; }
awk -v ns=$((end - start)) 'BEGIN { printf "hil: local bus run, in-process run and comparison: %.2f s wall\n", ns / 1e9 }'

"$bin/hil-rig-trajectory" "$scenario" "$duration" "$work/rig.csv"
if cmp "$work/hil/trajectory.csv" "$work/rig.csv"; then
  echo "hil: the trajectory is byte for byte the loopback rig's ($(($(wc -l <"$work/rig.csv") - 1)) samples)"
else
  echo "hil: FAILED: the trajectory over local:$bus differs from the loopback rig's"
  "$bin/hil-compare" "$work/hil/trajectory.csv" "$work/rig.csv" 0 0 || true
  exit 1
fi

python3 "$src/tools/dronecan/check_candump.py" --quiet \
  --require uavcan.equipment.esc.RawCommand,uavcan.protocol.NodeStatus,uavcan.equipment.esc.Status,quv.NavigationState,quv.ArmCommand,quv.TrajectoryCommand \
  "$work/fc.log" "$work/plant.log"

root=${XDG_RUNTIME_DIR:-}
case "$root" in /*) root=$root/quv-can ;; *) root=/tmp/quv-can-$(id -u) ;; esac
if [ -e "$root/$bus" ]; then
  echo "hil: FAILED: the bus folder $root/$bus is still there after every process left"
  ls -la "$root/$bus"
  exit 1
fi
echo "hil: ok"
