# tests/hal_backends: the host-side HAL backends.
#  - test_hal_backends (label unit): LoopbackBus, the candump log format and CandumpLogPort,
#    the POSIX clocks, FaultInjectionPort.
#  - test_local_bus (label unit): the local bus (hal/local_bus): its packet and folder rules,
#    several ports in one process, child processes (a killed peer, two starting at once), and
#    --can local:NAME through open_can_port.
#  - test_socketcan_port (label socketcan): SocketCanPort on a real kernel's vcan0, run through
#    tools/vcan-vm.sh (here if this kernel has vcan, else in a throwaway qemu VM), so it is
#    linked statically: the VM's rootfs is bare busybox.
quv_test(test_hal_backends unit
  test_loopback_bus.cpp
  test_candump.cpp
  test_posix_time.cpp
  test_fault_injection_port.cpp
)
target_link_libraries(test_hal_backends PRIVATE quv_hal_loopback quv_hal_candump quv_hal_posix quv_hal_faults)

quv_test(test_local_bus unit
  test_local_bus_wire.cpp
  test_local_bus_port.cpp
  test_local_bus_processes.cpp
  test_local_bus_host_port.cpp
)
target_link_libraries(test_local_bus PRIVATE quv_hal_local_bus quv_hal_host_port)

add_executable(test_socketcan_port test_socketcan_port.cpp)
target_link_libraries(test_socketcan_port PRIVATE quv_hal_socketcan GTest::gtest_main)
# Static for the bare VM; a sanitizer build cannot link statically (its runtime is a shared
# library, which tools/vcan-vm.sh copies into the VM with the binary).
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  target_link_options(test_socketcan_port PRIVATE -static)
endif()

# The whole binary in one VM boot (a few seconds warm; a cold cache about 20-30 s).
add_test(NAME socketcan.port
         COMMAND bash ${PROJECT_SOURCE_DIR}/tools/vcan-vm.sh
                 --copy $<TARGET_FILE:test_socketcan_port> -- $<TARGET_FILE:test_socketcan_port>)
set_tests_properties(socketcan.port PROPERTIES LABELS socketcan TIMEOUT 660)
