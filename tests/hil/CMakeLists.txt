# Host-in-the-loop: quv-plant, quv-fc and quv-cmd as separate processes over SocketCAN vcan0 (in a
# throwaway VM where this kernel has no CAN), or over the local bus (no VM; at the end), compared
# with the in-process simulation.
add_executable(hil-compare hil_compare.cpp)
target_link_libraries(hil-compare PRIVATE quv_sim)

# 200 s of the helix. Tolerance 0.05 m over the run, 0.001 m after 100 s: the app computes in
# float (as on the MCU) and the bus carries float32, the in-process run is double; the two part
# by up to 0.17 mm in the saturated first seconds and by under 5 µm after 100 s (measured,
# docs/bus.md). test_bus_in_the_loop gives the same figures to the last digit without a kernel.
add_test(NAME hil.helix_lockstep
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hil_test.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR} helix 200 0.05 0.001)
set_tests_properties(hil.helix_lockstep PROPERTIES LABELS hil TIMEOUT 1300)

# The same app and plant node over the in-process loopback bus (no kernel CAN needed).
quv_test(test_bus_in_the_loop closed-loop test_bus_in_the_loop.cpp)
target_link_libraries(test_bus_in_the_loop PRIVATE quv_fw_app quv_sim_node quv_hal_loopback quv_hal_posix)

# Real time: setpoints streamed from a CSV, then the setpoint-hold and navigation failsafes.
add_test(NAME hil.realtime_setpoints_and_failsafes
         COMMAND bash ${PROJECT_SOURCE_DIR}/tools/vcan-vm.sh --timeout 300
                 --copy ${CMAKE_BINARY_DIR}/bin/quv-plant --copy ${CMAKE_BINARY_DIR}/bin/quv-fc
                 --copy ${CMAKE_BINARY_DIR}/bin/quv-cmd --copy ${CMAKE_CURRENT_SOURCE_DIR}
                 -- sh ${CMAKE_CURRENT_SOURCE_DIR}/hil_realtime.sh ${CMAKE_BINARY_DIR}/bin
                    ${CMAKE_CURRENT_SOURCE_DIR}/setpoints_ascent.csv)
set_tests_properties(hil.realtime_setpoints_and_failsafes PROPERTIES LABELS hil TIMEOUT 360)

# Faults over real SocketCAN (the loopback versions with figures are tests/faults): an ESC that
# drops out mid-flight, and a node flooding the bus.
add_test(NAME hil.faults_esc_dropout_and_flood
         COMMAND bash ${PROJECT_SOURCE_DIR}/tools/vcan-vm.sh --timeout 300
                 --copy ${CMAKE_BINARY_DIR}/bin/quv-plant --copy ${CMAKE_BINARY_DIR}/bin/quv-fc
                 --copy ${CMAKE_BINARY_DIR}/bin/quv-cmd --copy ${CMAKE_BINARY_DIR}/bin/quv-can-flood
                 --copy ${CMAKE_CURRENT_SOURCE_DIR}
                 -- sh ${CMAKE_CURRENT_SOURCE_DIR}/hil_faults.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(hil.faults_esc_dropout_and_flood PROPERTIES LABELS "hil;faults" TIMEOUT 360)

# A parameter set over the bus (a DroneCAN tool, before arming) changes the flight.
quv_test(test_params_in_flight closed-loop test_params_in_flight.cpp)
target_link_libraries(test_params_in_flight PRIVATE quv_fw_app quv_sim_node quv_hal_loopback quv_hal_posix)

# The loopback rig's trajectory, written as quv-plant writes it: the byte-for-byte reference of
# hil.helix_lockstep_local (three processes over the local bus, no VM).
add_executable(hil-rig-trajectory hil_rig_trajectory.cpp)
target_link_libraries(hil-rig-trajectory PRIVATE quv_fw_app quv_sim_node quv_hal_loopback quv_hal_posix)

# The helix of hil.helix_lockstep as three processes over the local bus (no kernel CAN, no VM),
# at the same tolerances, and byte for byte the loopback rig's trajectory (hil_local.sh).
add_test(NAME hil.helix_lockstep_local
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hil_local.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR} helix 200 0.05 0.001)
set_tests_properties(hil.helix_lockstep_local PROPERTIES LABELS "hil;local-bus" TIMEOUT 600)

# Real time over the local bus: quv-plant --start-on-arm starts once the FC is armed (3 s of wall time).
add_test(NAME hil.local_realtime_start_on_arm
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hil_realtime_local.sh ${CMAKE_BINARY_DIR}/bin 3)
set_tests_properties(hil.local_realtime_start_on_arm PROPERTIES LABELS "hil;local-bus" TIMEOUT 180)
