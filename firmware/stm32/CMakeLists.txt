# The STM32 board layer (register maps of our own, RM0090 names) and the images built on it.
add_library(quv_stm32 INTERFACE)
target_include_directories(quv_stm32 INTERFACE include)

add_library(quv_stm32f4_vectors OBJECT src/vectors_stm32f4.cpp)
target_link_libraries(quv_stm32f4_vectors PUBLIC quv_cortex_m)

set(QUV_CORTEX_M_LD_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../cortex_m)
# The chip's flash and the contiguous SRAM its linker script gives the images (stm32f405.ld,
# stm32f205.ld: the same 1 MiB and 128 KiB).
set(QUV_CHIP_LD ${CMAKE_CURRENT_SOURCE_DIR}/${QUV_CHIP}.ld)
set(QUV_CHIP_FLASH_BYTES 1048576)
set(QUV_CHIP_RAM_BYTES 131072)
find_program(QUV_PYTHON3 python3 REQUIRED)

# quv_add_image(<name> LINKER_SCRIPT <ld> SOURCES <...> LIBS <...>): <name>.elf with its .bin,
# .hex and .map beside it, and the size report printed after every link.
function(quv_add_image name)
  cmake_parse_arguments(IMG "" "LINKER_SCRIPT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${IMG_SOURCES})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf")
  target_link_libraries(${name} PRIVATE ${IMG_LIBS})
  target_link_options(${name} PRIVATE -T${IMG_LINKER_SCRIPT} -L${QUV_CORTEX_M_LD_DIR}
                      -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}.map)
  set_target_properties(${name} PROPERTIES LINK_DEPENDS "${IMG_LINKER_SCRIPT};${QUV_CORTEX_M_LD_DIR}/cortex_m.ld")
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:${name}> $<TARGET_FILE_DIR:${name}>/${name}.bin
    COMMAND ${CMAKE_OBJCOPY} -O ihex $<TARGET_FILE:${name}> $<TARGET_FILE_DIR:${name}>/${name}.hex
    COMMAND ${QUV_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/firmware/image_report.py $<TARGET_FILE:${name}>
            --flash ${QUV_CHIP_FLASH_BYTES} --ram ${QUV_CHIP_RAM_BYTES} --callgraph-dir ${CMAKE_BINARY_DIR}
    VERBATIM)
endfunction()

quv_add_image(quv-insn-bench-${QUV_QEMU_BOARD}
  LINKER_SCRIPT ${QUV_CHIP_LD}
  SOURCES images/insn_bench.cpp
  LIBS quv_cortex_m quv_stm32f4_vectors quv_stm32 quv_semihosting quv_fw_app)
# The same bench with the law and the allocation in Q15.16 (tools/insn-count.sh --scalar fixed).
quv_add_image(quv-insn-bench-fixed-${QUV_QEMU_BOARD}
  LINKER_SCRIPT ${QUV_CHIP_LD}
  SOURCES images/insn_bench.cpp
  LIBS quv_cortex_m quv_stm32f4_vectors quv_stm32 quv_semihosting quv_fw_app_fixed)

# The flight controller on QEMU's board: SLCAN on USART1, lockstep (tests/pil).
quv_add_image(quv-fc-${QUV_QEMU_BOARD}
  LINKER_SCRIPT ${QUV_CHIP_LD}
  SOURCES images/fc_qemu.cpp src/usart_stream.cpp
  LIBS quv_cortex_m quv_stm32f4_vectors quv_stm32 quv_fw_app quv_hal_slcan)

# The board image and its flashing are the STM32F405's: the F205's clock tree (120 MHz from its
# own PLL limits) is not written yet.
if(NOT QUV_CHIP STREQUAL "stm32f405")
  return()
endif()

# The flight controller on an STM32F405 board: bxCAN on CAN1, TIM3 control loop, IWDG. The one to
# flash (the flash target below).
quv_add_image(quv-fc-stm32f405
  LINKER_SCRIPT ${QUV_CHIP_LD}
  SOURCES images/fc_board.cpp src/clock_tree.cpp
  LIBS quv_cortex_m quv_stm32f4_vectors quv_stm32 quv_fw_app quv_hal_bxcan)

# Flashing the board image (README, "Flashing a board"): openocd with an ST-Link (the default),
# st-flash (stlink-tools), or USB DFU with the board in its ROM bootloader (BOOT0 high, dfu-util).
find_program(QUV_OPENOCD openocd)
find_program(QUV_ST_FLASH st-flash)
find_program(QUV_DFU_UTIL dfu-util)
set(QUV_FLASH_IMAGE $<TARGET_FILE:quv-fc-stm32f405>)
set(QUV_FLASH_BIN $<TARGET_FILE_DIR:quv-fc-stm32f405>/quv-fc-stm32f405.bin)
function(quv_flash_target name tool)
  if(${tool})
    add_custom_target(${name} COMMAND ${ARGN} DEPENDS quv-fc-stm32f405 USES_TERMINAL VERBATIM)
  else()
    add_custom_target(${name} COMMAND ${CMAKE_COMMAND} -E echo "${name}: ${tool} not found (bash tools/setup.sh)"
                      COMMAND ${CMAKE_COMMAND} -E false VERBATIM)
  endif()
endfunction()
quv_flash_target(flash QUV_OPENOCD ${QUV_OPENOCD} -f interface/stlink.cfg -f target/stm32f4x.cfg
                 -c "program ${QUV_FLASH_IMAGE} verify reset exit")
quv_flash_target(flash-stlink QUV_ST_FLASH ${QUV_ST_FLASH} --reset write ${QUV_FLASH_BIN} 0x08000000)
quv_flash_target(flash-dfu QUV_DFU_UTIL ${QUV_DFU_UTIL} -a 0 -s 0x08000000:leave -D ${QUV_FLASH_BIN})
