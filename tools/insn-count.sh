#!/usr/bin/env bash
# Instructions of one full control step of the flight controller on the MCU, counted in QEMU.
#
#   tools/insn-count.sh [--target stm32f405|stm32f205] [--scalar float|fixed] [--keep DIR]
#
# --target stm32f205 is the Cortex-M3 (no FPU: the float law in soft float) on QEMU's netduino2.
# --scalar fixed runs the image whose law and allocation are in Q15.16 (quv-insn-bench-fixed-*,
# the app built with QUV_FC_LAW_FIXED; docs/fixed_point.md).
#
# Flies 10 s of the helix on the host (quv-sim, thruster model, 1,001 navigation states), then
# runs the measurement image (firmware/stm32/images/insn_bench.cpp) on those states in
# qemu-system-arm under -icount shift=0, where TIM2 counts executed instructions. Prints min,
# median and max per part. The full step is measured twice, with the navigation state in
# quv.NavigationState (8 frames) and in quv.CompactNavigationState (4 frames, the message for fast
# loops); the last line, "full step: MIN MEDIAN MAX instructions", is the compact one. Builds what
# it needs (the host preset for quv-sim, the target's preset for the image).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
target=stm32f405
scalar=float
keep=""

usage() { echo "usage: tools/insn-count.sh [--target stm32f405|stm32f205] [--scalar float|fixed] [--keep DIR]" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --target) target=${2:?}; shift 2 ;;
    --scalar) scalar=${2:?}; shift 2 ;;
    --keep) keep=${2:?}; shift 2 ;;
    -h|--help) usage ;;
    *) echo "insn-count: error: unknown argument '$1'" >&2; usage ;;
  esac
done
case "$target" in
  stm32f405) machine=netduinoplus2 ;;
  stm32f205) machine=netduino2 ;;
  *) echo "insn-count: error: unknown --target '$target' (expected stm32f405 or stm32f205)" >&2; exit 2 ;;
esac
case "$scalar" in
  float) image=quv-insn-bench-$machine ;;
  fixed) image=quv-insn-bench-fixed-$machine ;;
  *) echo "insn-count: error: unknown --scalar '$scalar' (expected float or fixed)" >&2; exit 2 ;;
esac
for tool in qemu-system-arm arm-none-eabi-g++ python3; do
  command -v "$tool" > /dev/null || { echo "insn-count: error: $tool not found (run tools/setup.sh)" >&2; exit 1; }
done

cd "$here"
if [ ! -x build/host/bin/quv-sim ]; then
  cmake --preset host > /dev/null
  cmake --build --preset host --target quv-sim > /dev/null
fi
[ -f "build/$target/CMakeCache.txt" ] || cmake --preset "$target" > /dev/null
cmake --build --preset "$target" --target "$image" > /dev/null

work=${keep:-$(mktemp -d)}
mkdir -p "$work"
[ -n "$keep" ] || trap 'rm -rf "$work"' EXIT
build/host/bin/quv-sim run --scenario helix --actuators thrusters --duration 10 --dt 0.001 --no-plots \
  --out "$work/helix" > /dev/null
# 48-byte records: uint64 time in µs, then the ten NavigationState floats, little-endian.
python3 - "$work/helix/trajectory.csv" "$work/states.bin" <<'PY'
import csv, struct, sys
names = ["xi", "eta", "zeta", "phi", "theta", "u", "v", "w", "p", "q"]
with open(sys.argv[1], newline="") as f, open(sys.argv[2], "wb") as out:
    for row in list(csv.DictReader(f))[:1001]:
        out.write(struct.pack("<Q10f", round(float(row["t"]) * 1e6), *(float(row[n]) for n in names)))
PY
cd "$work"
timeout 600 qemu-system-arm -M "$machine" -nodefaults -display none -monitor none -serial null -no-reboot \
  -icount shift=0,align=off,sleep=off -semihosting-config enable=on,target=native \
  -kernel "$here/build/$target/bin/$image.elf" 2>&1
