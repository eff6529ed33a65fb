#!/usr/bin/env bash
# Installs the build and plotting dependencies from Debian's packages. Idempotent: a second run
# only checks. Needs root (or sudo) the first time.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev
  python3 python3-matplotlib python3-numpy
  # SocketCAN tests where the kernel has no CAN: tools/vcan-vm.sh boots a VM (it also fetches the
  # kernel package itself on first use)
  qemu-system-x86 busybox-static
  # The MCU images (preset stm32f405), run in QEMU (tests labelled qemu and pil), and flashed
  # (the flash target: an ST-Link with openocd or st-flash, or USB DFU)
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm
  openocd stlink-tools dfu-util
  # The fuzz preset (tools/fuzz.sh): clang, libFuzzer (libclang_rt.fuzzer is in libclang-rt-14-dev)
  # and llvm-symbolizer for the sanitizers' stack traces (in llvm-14)
  clang-14 libclang-rt-14-dev llvm-14
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
echo "setup: installing ${missing[*]}"
"${sudo_cmd[@]}" apt-get update -q
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
