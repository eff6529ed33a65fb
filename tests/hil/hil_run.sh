#!/bin/sh
# Host-in-the-loop run on vcan0 (busybox ash in the VM, or any POSIX sh where vcan0 exists), or
# on any other --can port (local:NAME, hil_local.sh): quv-plant --lockstep, quv-fc --lockstep and
# quv-cmd as three processes, then the in-process simulation of the same scenario with the same
# thruster model, then hil-compare.
# usage: hil_run.sh BIN_DIR OUT_DIR SCENARIO DURATION_S TOL_WHOLE_M TOL_AFTER_100S_M LOG_BYTES [CAN]
set -u
B=$1; O=$2; S=$3; D=$4; TOL=$5; TOL_STEADY=$6; LOG_BYTES=$7; CAN=${8:-vcan0}
mkdir -p "$O"
start=$(date +%s)
"$B/quv-plant" --can "$CAN" --lockstep --start-on-arm --scenario "$S" --duration "$D" --out "$O/hil" \
  --log "$O/plant.log" 2>"$O/plant.err" &
plant=$!
"$B/quv-fc" --can "$CAN" --lockstep --status-every 0 --log "$O/fc.log" 2>"$O/fc.err" &
fc=$!
"$B/quv-cmd" --can "$CAN" --timeout 30 fly --trajectory "$S"
cmd_rc=$?
wait $plant
plant_rc=$?
kill $fc 2>/dev/null
wait $fc
end=$(date +%s)
cat "$O/plant.err" "$O/fc.err"
if [ $cmd_rc -ne 0 ] || [ $plant_rc -ne 0 ]; then
  echo "hil: FAILED (quv-cmd $cmd_rc, quv-plant $plant_rc)"
  exit 1
fi
steps=$(($(wc -l <"$O/hil/trajectory.csv") - 1))
echo "hil: $steps lockstep steps of simulated time in $((end - start)) s wall"
"$B/quv-sim" run --scenario "$S" --actuators thrusters --dt 0.001 --duration "$D" --no-plots --out "$O/inproc" >/dev/null || exit 1
"$B/hil-compare" "$O/hil/trajectory.csv" "$O/inproc/trajectory.csv" "$TOL" "$TOL_STEADY"
rc=$?
# The trajectory's hash, for a byte-for-byte comparison outside the VM (hil_test.sh).
if command -v sha256sum >/dev/null 2>&1; then
  echo "hil: trajectory sha256 $(sha256sum <"$O/hil/trajectory.csv" | cut -d' ' -f1)"
fi
# The head of each bus log, for the independent decoder on the host.
for f in fc plant; do
  echo "----- BEGIN $f.log"
  head -c "$LOG_BYTES" "$O/$f.log" | sed '$d'
  echo "----- END $f.log"
done
exit $rc
