#!/usr/bin/env bash
# ctest `hil.*`: host-in-the-loop over real SocketCAN vcan0 (in a throwaway VM where this kernel
# has no CAN: tools/vcan-vm.sh), then the independent DroneCAN decoder over the bus logs.
# usage: hil_test.sh BIN_DIR SOURCE_DIR SCENARIO DURATION_S TOL_WHOLE_M TOL_AFTER_100S_M
set -euo pipefail
bin=$1; src=$2; scenario=$3; duration=$4; tol=$5; tol_steady=$6
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
guest_out=/tmp/quv-hil-$scenario

set +e
bash "$src/tools/vcan-vm.sh" --timeout 1200 \
  --copy "$bin/quv-plant" --copy "$bin/quv-fc" --copy "$bin/quv-cmd" --copy "$bin/quv-sim" --copy "$bin/hil-compare" \
  --copy "$src/tests/hil/hil_run.sh" \
  -- sh "$src/tests/hil/hil_run.sh" "$bin" "$guest_out" "$scenario" "$duration" "$tol" "$tol_steady" 400000 >"$work/run.txt"
rc=$?
set -e
# Everything but the log excerpts, for the test's output.
awk '/^----- BEGIN /{skip=1} !skip{print} /^----- END /{skip=0}' "$work/run.txt"
[ "$rc" -eq 0 ] || { echo "hil: the run failed (exit $rc)"; exit 1; }

for f in fc plant; do
  awk -v f="$f.log" '$0 == "----- BEGIN " f {on=1; next} $0 == "----- END " f {on=0} on' "$work/run.txt" >"$work/$f.log"
done
# Lockstep logs carry the wall clock (seconds since the epoch), not the simulated time.
for f in fc plant; do
  awk -v f="$f" 'NR == 1 { t = substr($1, 2) + 0; if (t < 1.6e9) { print "hil: " f ".log starts at " t " s, not at a wall-clock time"; exit 1 } }' \
    "$work/$f.log" || exit 1
done
python3 "$src/tools/dronecan/check_candump.py" --quiet \
  --require uavcan.equipment.esc.RawCommand,uavcan.protocol.NodeStatus,uavcan.equipment.esc.Status,quv.NavigationState,quv.ArmCommand,quv.TrajectoryCommand \
  "$work/fc.log" "$work/plant.log"
# Byte for byte the in-process loopback rig's trajectory, as hil.helix_lockstep_local asserts of
# the local bus? Said, not asserted: the VM's emulated CPU may take other glibc libm paths
# (no FMA) than the host's, so equal bytes are not promised; hil-compare's figures are the test.
vm_hash=$(sed -n 's/^hil: trajectory sha256 //p' "$work/run.txt")
if [ -n "$vm_hash" ] && "$bin/hil-rig-trajectory" "$scenario" "$duration" "$work/rig.csv"; then
  if [ "$vm_hash" = "$(sha256sum <"$work/rig.csv" | cut -d' ' -f1)" ]; then
    echo "hil: the trajectory over SocketCAN is byte for byte the loopback rig's (and so the local bus run's)"
  else
    echo "hil: note: the trajectory over SocketCAN differs from the loopback rig's in its bytes"
  fi
fi
echo "hil: ok"
