# The unit tests of the control core and the DroneCAN codec, compiled for the Cortex-M4F with
# GoogleTest's own sources (Debian's googletest) and run in QEMU (ctest label qemu, in the host
# build): the same test files as on the host, on the target's compiler, libm and float.
#  - in the cross build (preset stm32f405): the test images;
#  - in the host build: the ctest entries that run them in qemu-system-arm, the verdict QEMU's exit
#    status (semihosting).
if(NOT CMAKE_CROSSCOMPILING)
  set(QUV_IMAGES ${PROJECT_SOURCE_DIR}/build/stm32f405/bin)
  foreach(suite control codec)
    set(filter "")
    # The one test that lists a directory, which semihosting cannot do.
    if(suite STREQUAL codec)
      set(filter "--gtest_filter=-DroneCanOwnTypes.EveryFileIsCoveredAndInTheVendorRange")
    endif()
    add_test(NAME qemu.${suite}_tests
             COMMAND timeout 600 qemu-system-arm -M netduinoplus2 -nodefaults -display none -monitor none
                     -serial null -no-reboot -semihosting-config enable=on,target=native
                     -kernel ${QUV_IMAGES}/quv-tests-${suite}-netduinoplus2.elf -append "${filter}")
    set_tests_properties(qemu.${suite}_tests PROPERTIES LABELS qemu TIMEOUT 700 FIXTURES_REQUIRED stm32f405_images)
  endforeach()
  return()
endif()

set(QUV_GTEST_SRC /usr/src/googletest/googletest)
if(NOT EXISTS ${QUV_GTEST_SRC}/src/gtest-all.cc)
  message(STATUS "no GoogleTest sources in ${QUV_GTEST_SRC}: no test images (install googletest)")
  return()
endif()

# GoogleTest without what a bare-metal newlib lacks: threads, POSIX regex, death tests, exceptions,
# RTTI, stream redirection. gnu++17: newlib's POSIX declarations (fileno, strdup) need it.
set(QUV_GTEST_DEFS GTEST_HAS_PTHREAD=0 GTEST_HAS_POSIX_RE=0 GTEST_HAS_DEATH_TEST=0 GTEST_HAS_EXCEPTIONS=0
    GTEST_HAS_RTTI=0 GTEST_HAS_STREAM_REDIRECTION=0 _POSIX_PATH_MAX=256)
add_library(quv_target_gtest STATIC ${QUV_GTEST_SRC}/src/gtest-all.cc)
target_include_directories(quv_target_gtest SYSTEM PUBLIC ${QUV_GTEST_SRC}/include PRIVATE ${QUV_GTEST_SRC})
target_compile_definitions(quv_target_gtest PUBLIC ${QUV_GTEST_DEFS})
set_target_properties(quv_target_gtest PROPERTIES CXX_EXTENSIONS ON)
target_compile_options(quv_target_gtest PRIVATE -w)

set(QUV_TESTS ${PROJECT_SOURCE_DIR}/tests)
set(QUV_TARGET_TEST_LD ${CMAKE_CURRENT_SOURCE_DIR}/tests_stm32f405.ld)

# quv_target_tests(<name> SOURCES <...> LIBS <...>): a test image <name>.elf.
function(quv_target_tests name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/target_main.cpp
                 ${CMAKE_CURRENT_SOURCE_DIR}/target_runtime.cpp ${PROJECT_SOURCE_DIR}/firmware/cortex_m/src/startup.cpp
                 ${PROJECT_SOURCE_DIR}/firmware/cortex_m/src/fault.cpp)
  set_target_properties(${name} PROPERTIES SUFFIX ".elf" CXX_EXTENSIONS ON)
  target_link_libraries(${name} PRIVATE quv_target_gtest quv_stm32f4_vectors quv_semihosting ${T_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/firmware/cortex_m/include)
  # The host tests mix float and double on purpose (float against double expectations).
  target_compile_options(${name} PRIVATE -Wno-double-promotion -Wno-unused-function)
  # stdio over semihosting (rdimon), with printf's float conversions (GoogleTest's messages and
  # std::to_string(double) need them; without, newlib-nano's %f corrupts what follows).
  target_link_options(${name} PRIVATE -T${QUV_TARGET_TEST_LD} -L${PROJECT_SOURCE_DIR}/firmware/cortex_m --specs=rdimon.specs -Wl,--wrap=_sbrk -u _printf_float
                      -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}.map)
endfunction()

quv_target_tests(quv-tests-control-netduinoplus2
  SOURCES
    ${QUV_TESTS}/control/test_scalar_math.cpp ${QUV_TESTS}/control/test_frames.cpp
    ${QUV_TESTS}/control/test_reference.cpp ${QUV_TESTS}/control/test_outer_law.cpp
    ${QUV_TESTS}/control/test_derivative_filter.cpp ${QUV_TESTS}/control/test_vehicle_model.cpp
    ${QUV_TESTS}/control/test_nitsmc.cpp ${QUV_TESTS}/control/test_backstepping.cpp
    ${QUV_TESTS}/control/test_controller.cpp ${QUV_TESTS}/control/test_allocation.cpp
    ${QUV_TESTS}/control/test_rational_power.cpp ${QUV_TESTS}/control/test_portable_math.cpp
    ${QUV_TESTS}/control/test_paper_defaults.cpp
    ${PROJECT_SOURCE_DIR}/sim_host/src/plant.cpp
  LIBS quv_control)
target_include_directories(quv-tests-control-netduinoplus2 PRIVATE ${PROJECT_SOURCE_DIR}/sim_host/include
                           ${QUV_TESTS}/control)

quv_target_tests(quv-tests-codec-netduinoplus2
  SOURCES
    ${QUV_TESTS}/hal/test_dronecan_bits.cpp ${QUV_TESTS}/hal/test_dronecan_float16.cpp
    ${QUV_TESTS}/hal/test_dronecan_crc.cpp ${QUV_TESTS}/hal/test_dronecan_signatures.cpp
    ${QUV_TESTS}/hal/test_dronecan_can_id.cpp ${QUV_TESTS}/hal/test_dronecan_transmit.cpp
    ${QUV_TESTS}/hal/test_dronecan_receive.cpp ${QUV_TESTS}/hal/test_dronecan_messages.cpp
    ${QUV_TESTS}/hal/test_dronecan_service_types.cpp ${QUV_TESTS}/hal/test_dronecan_service_signatures.cpp
    ${QUV_TESTS}/hal/test_dronecan_service_transport.cpp
    ${PROJECT_SOURCE_DIR}/hal/dronecan/src/dsdl_normalize.cpp
  LIBS quv_dronecan)
# The signature test reads the project's .uavcan files: through semihosting, from the host.
target_compile_definitions(quv-tests-codec-netduinoplus2 PRIVATE QUV_DSDL_DIR="${PROJECT_SOURCE_DIR}/tools/dsdl")
