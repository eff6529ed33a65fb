# Cross toolchain for the Cortex-M images: Debian's gcc-arm-none-eabi with newlib-nano.
# The core is chosen by QUV_MCU_CORE (cortex-m4f: STM32F405, hard single-precision float;
# cortex-m3: STM32F205, no FPU). The preset sets it; firmware/CMakeLists.txt builds the images.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "objcopy for .bin and .hex")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "size for the size report")
# Without a linker script the compiler checks would try to link a host-style program.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(QUV_MCU_CORE "cortex-m4f" CACHE STRING "cortex-m4f or cortex-m3")
if(QUV_MCU_CORE STREQUAL "cortex-m4f")
  set(_cpu "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
elseif(QUV_MCU_CORE STREQUAL "cortex-m3")
  set(_cpu "-mcpu=cortex-m3 -mthumb -mfloat-abi=soft")
else()
  message(FATAL_ERROR "QUV_MCU_CORE must be cortex-m4f or cortex-m3, not '${QUV_MCU_CORE}'")
endif()

# -ffp-contract=off: no fused multiply-adds, so the target computes what the host computes.
# -fno-math-errno: sqrtf is one instruction instead of a libm call that may set errno.
# -fcallgraph-info=su: each object's call graph and frame sizes, for the build's stack bound
# (tools/firmware/image_report.py); under LTO, the link writes them per image (<image>.elf.ltrans*.ci).
# -flto: the control step crosses the codec, the node, the app and the core, one library each;
# inlined across them the full step is 7 % shorter (tools/insn-count.sh: 4,445 -> 4,152 instructions,
# the same commands bit for bit). One partition: one call graph file per image, small images.
set(_common "${_cpu} -ffunction-sections -fdata-sections -ffp-contract=off -fno-math-errno -fcallgraph-info=su -flto -flto-partition=one")
set(CMAKE_C_FLAGS_INIT "${_common}")
set(CMAKE_CXX_FLAGS_INIT "${_common} -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_ASM_FLAGS_INIT "${_cpu}")
# The reset and fault handlers reach main() and the fault recorder from assembly, which the
# link-time optimiser does not see: named here as referenced, or it would drop them as unused.
set(CMAKE_EXE_LINKER_FLAGS_INIT
    "${_cpu} --specs=nano.specs -nostartfiles -Wl,--gc-sections -Wl,--undefined=main -Wl,--undefined=quv_fault_from_exception")

# Headers of the build machine (Eigen) are found, libraries and programs of the target only.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# Release is -O3 -g, set as the cache's value (a *_INIT value would get CMake's own "-O3 -DNDEBUG"
# appended). -O3, not -O2: the control step takes 15 % fewer instructions for 16 KB more flash
# (tools/insn-count.sh, README "On the MCU"), and the flash is 95 % free. -g: the .elf carries debug
# information (the flashed .bin and .hex do not), so the program counter of a fault the board
# reports turns into a source line with arm-none-eabi-addr2line.
set(CMAKE_C_FLAGS_RELEASE "-O3 -g -DNDEBUG" CACHE STRING "C flags of the Release build")
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -g -DNDEBUG" CACHE STRING "C++ flags of the Release build")
