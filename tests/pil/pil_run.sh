#!/usr/bin/env bash
# Processor-in-the-loop: the flight-controller image in QEMU (netduinoplus2, an STM32F405; SLCAN
# on its USART1), the plant and the commander on the host, all on one quv-can-hub bus, in
# lockstep. Then the same scenario with the host build of the same app (quv-fc) in QEMU's place,
# and the two trajectories compared: byte for byte (--exact), or by hil-compare's tolerances.
# Both bus logs go through the independent DroneCAN checker.
#
# usage: pil_run.sh BIN_DIR FC_IMAGE OUT_DIR SCENARIO DURATION_S (--exact | TOL_WHOLE_M TOL_AFTER_100S_M)
# The navigation state goes in quv.NavigationState, or with NAV_MESSAGE=compact in the environment
# in quv.CompactNavigationState.
set -u
nav_message=${NAV_MESSAGE:-full}
case "$nav_message" in
  full) nav_type=quv.NavigationState ;;
  compact) nav_type=quv.CompactNavigationState ;;
  *) echo "pil: NAV_MESSAGE must be full or compact, not '$nav_message'" >&2; exit 2 ;;
esac
B=$1; IMAGE=$2; O=$3; S=$4; D=$5; shift 5
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
rm -rf "$O" && mkdir -p "$O"
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; }
trap cleanup EXIT

# One lockstep run of the scenario with the flight controller given by $2 (qemu or host).
fly() {
  local dir=$O/$1 fc=$2
  mkdir -p "$dir"
  pids=()
  local upstream=()
  if [ "$fc" = qemu ]; then
    # -icount: the guest's time follows its instructions, so the run does not depend on the
    # host's speed; the chardev is QEMU's serial0, USART1 of the image.
    timeout 900 qemu-system-arm -M netduinoplus2 -nodefaults -display none -monitor none -no-reboot \
      -icount shift=0,align=off,sleep=off \
      -chardev socket,id=uart1,path="$dir/uart1.sock",server=on,wait=off -serial chardev:uart1 \
      -kernel "$IMAGE" >"$dir/qemu.err" 2>&1 &
    pids+=($!)
    for _ in $(seq 50); do [ -S "$dir/uart1.sock" ] && break; sleep 0.1; done
    upstream=(--connect "slcan:unix:$dir/uart1.sock")
  fi
  "$B/quv-can-hub" --listen "$dir/bus.sock" "${upstream[@]}" --log "$dir/bus.log" 2>"$dir/hub.err" &
  pids+=($!)
  for _ in $(seq 50); do [ -S "$dir/bus.sock" ] && break; sleep 0.1; done
  if [ "$fc" = host ]; then
    "$B/quv-fc" --can "slcan:unix:$dir/bus.sock" --lockstep --status-every 0 2>"$dir/fc.err" &
    pids+=($!)
  fi
  local start end
  start=$(date +%s%N)
  "$B/quv-plant" --can "slcan:unix:$dir/bus.sock" --lockstep --start-on-arm --scenario "$S" --duration "$D" \
    --nav-message "$nav_message" --out "$dir/run" 2>"$dir/plant.err" &
  local plant=$!
  "$B/quv-cmd" --can "slcan:unix:$dir/bus.sock" --timeout 60 fly --trajectory "$S" >"$dir/cmd.out" 2>&1
  local cmd_rc=$?
  wait $plant
  local plant_rc=$?
  end=$(date +%s%N)
  cleanup
  cat "$dir/plant.err"
  if [ $cmd_rc -ne 0 ] || [ $plant_rc -ne 0 ]; then
    echo "pil: $1 FAILED (quv-cmd $cmd_rc, quv-plant $plant_rc)"
    cat "$dir/cmd.out" "$dir"/*.err
    exit 1
  fi
  local steps=$(($(wc -l <"$dir/run/trajectory.csv") - 1))
  awk -v n="$steps" -v ns=$((end - start)) -v what="$1" \
    'BEGIN { printf "pil: %s: %d lockstep steps in %.1f s wall (%.0f steps/s)\n", what, n, ns / 1e9, n / (ns / 1e9) }'
}

fly qemu qemu
fly host host

rc=0
if [ "${1:-}" = --exact ]; then
  if cmp -s "$O/qemu/run/trajectory.csv" "$O/host/run/trajectory.csv"; then
    echo "pil: the trajectories are identical, byte for byte"
  else
    echo "pil: FAILED: the trajectories differ"
    "$B/hil-compare" "$O/qemu/run/trajectory.csv" "$O/host/run/trajectory.csv" 0 0
    rc=1
  fi
else
  "$B/hil-compare" "$O/qemu/run/trajectory.csv" "$O/host/run/trajectory.csv" "$1" "$2" || rc=1
fi
python=$(command -v python3)
for log in "$O/qemu/bus.log" "$O/host/bus.log"; do
  "$python" "$top/tools/dronecan/check_candump.py" --quiet \
    --require uavcan.equipment.esc.RawCommand,uavcan.protocol.NodeStatus,$nav_type "$log" || rc=1
done
[ $rc -eq 0 ] && echo "pil: passed"
exit $rc
