include(GoogleTest)

# One executable per layer, so a failure points at the layer.
function(quv_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE quv_sim GTest::gtest_main)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(control)
add_subdirectory(hal)
add_subdirectory(sim_host)
add_subdirectory(closed_loop)
add_subdirectory(cli)
add_subdirectory(vcan_vm)
add_subdirectory(hil)
add_subdirectory(hal_backends)
add_subdirectory(dronecan_log)
add_subdirectory(firmware)
