#!/usr/bin/env bash
# Instructions of the fixed-point scalar's operations and of one law step on a Cortex-M3, counted
# in QEMU netduino2 (STM32F205) under -icount shift=0 (docs/fixed_point.md, "Cost on the
# Cortex-M3"). A bench of the scalar on its own, compiled here with the toolchain file's Cortex-M3
# flags and -O3 (the app's Cortex-M3 images are the stm32f205 preset's: tools/insn-count.sh
# --target stm32f205). Needs arm-none-eabi-g++ and qemu-system-arm
# (tools/setup.sh) and the host build's generated parameter header (cmake --preset host).
#
#   tools/fixed-insn-m3.sh [--keep DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
keep=""
case "${1:-}" in
  --keep) keep=${2:?}; shift 2 ;;
  "") ;;
  *) echo "usage: tools/fixed-insn-m3.sh [--keep DIR]" >&2; exit 2 ;;
esac
for tool in arm-none-eabi-g++ qemu-system-arm; do
  command -v "$tool" > /dev/null || { echo "fixed-insn-m3: error: $tool not found (run tools/setup.sh)" >&2; exit 1; }
done
[ -f "$here/build/host/generated/quv/params/defaults.hpp" ] || cmake --preset host > /dev/null
work=${keep:-$(mktemp -d)}
mkdir -p "$work"
[ -n "$keep" ] || trap 'rm -rf "$work"' EXIT

cpu="-mcpu=cortex-m3 -mthumb -mfloat-abi=soft"
arm-none-eabi-g++ $cpu -O3 -std=c++17 -DNDEBUG -ffunction-sections -fdata-sections -ffp-contract=off \
  -fno-math-errno -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit -Wno-psabi \
  -I"$here/control/include" -I"$here/build/host/generated" -I/usr/include/eigen3 \
  -I"$here/firmware/cortex_m/include" -I"$here/firmware/stm32/include" \
  "$here/tools/fixed_insn/m3_bench.cpp" "$here/firmware/cortex_m/src/startup.cpp" \
  "$here/firmware/cortex_m/src/fault.cpp" "$here/firmware/cortex_m/src/runtime.cpp" \
  "$here/firmware/cortex_m/src/semihosting.cpp" \
  -T "$here/firmware/stm32/stm32f205.ld" -Wl,--defsym=__stack_size=16384 -L"$here/firmware/cortex_m" \
  --specs=nano.specs -nostartfiles -Wl,--gc-sections -o "$work/fixed-insn-m3.elf"
timeout 300 qemu-system-arm -M netduino2 -nographic -monitor none -serial none \
  -semihosting-config enable=on,target=native -icount shift=0,align=off,sleep=off \
  -kernel "$work/fixed-insn-m3.elf"
