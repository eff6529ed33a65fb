cmake_minimum_required(VERSION 3.22)
project(quv_fc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow)

if(CMAKE_CROSSCOMPILING)
  # The MCU images (presets stm32f405, ...; toolchain firmware/cmake/arm-none-eabi.cmake): the
  # control core, the codec and node glue, and the app, compiled unchanged, with the board layers.
  # Eigen is the build machine's headers.
  find_package(Eigen3 3.4 REQUIRED NO_MODULE NO_CMAKE_FIND_ROOT_PATH)
  # An explicit double in float code passes -Wdouble-promotion: tests also look for soft-double
  # calls in the images (firmware/stm32/CMakeLists.txt).
  add_compile_options(-Wdouble-promotion)
  # The chip and its QEMU board follow the core: the Cortex-M4F images are for the STM32F405 (QEMU
  # netduinoplus2), the Cortex-M3 ones for the STM32F205 (QEMU netduino2), which has no FPU.
  if(QUV_MCU_CORE STREQUAL "cortex-m3")
    set(QUV_CHIP stm32f205)
    set(QUV_QEMU_BOARD netduino2)
  else()
    set(QUV_CHIP stm32f405)
    set(QUV_QEMU_BOARD netduinoplus2)
  endif()
  add_subdirectory(control)
  add_subdirectory(hal)
  add_subdirectory(firmware)
  if(QUV_CHIP STREQUAL "stm32f405")
    add_subdirectory(tests/target)  # the M3's test images come with its fixed-point loop (issue 7)
  endif()
  return()
endif()

# The fuzz build (preset fuzz): the libFuzzer targets and only the libraries they link.
option(QUV_FUZZ "Build only the libFuzzer targets of tests/fuzz (preset fuzz)" OFF)
if(QUV_FUZZ)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
  find_package(nlohmann_json 3 REQUIRED)
  add_subdirectory(control EXCLUDE_FROM_ALL)
  add_subdirectory(hal EXCLUDE_FROM_ALL)
  add_subdirectory(firmware EXCLUDE_FROM_ALL)
  add_subdirectory(sim_host EXCLUDE_FROM_ALL)
  add_subdirectory(tests/fuzz)
  return()
endif()

option(QUV_BUILD_TESTS "Build the test suite" ON)
option(QUV_BUILD_BENCH "Build quv-bench (Google Benchmark)" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

add_subdirectory(control)
add_subdirectory(hal)
add_subdirectory(firmware)
add_subdirectory(sim_host)
add_subdirectory(tools)

if(QUV_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
