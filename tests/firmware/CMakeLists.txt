# tests/firmware: the flight-controller app's reaction to bad input, on its own
# (FlightController) and through FcNode on the in-process loopback bus with hand-made frames.
quv_test(test_flight_controller unit test_flight_controller.cpp)
target_link_libraries(test_flight_controller PRIVATE quv_fw_app quv_hal_loopback)
quv_test(test_esc_monitor unit test_esc_monitor.cpp)
target_link_libraries(test_esc_monitor PRIVATE quv_fw_app)
quv_test(test_failsafe_cause unit test_failsafe_cause.cpp)
target_link_libraries(test_failsafe_cause PRIVATE quv_fw_app)
quv_test(test_peer_monitor unit test_peer_monitor.cpp)
target_link_libraries(test_peer_monitor PRIVATE quv_fw_app)
quv_test(test_nav_stamp_extender unit test_nav_stamp_extender.cpp)
target_link_libraries(test_nav_stamp_extender PRIVATE quv_fw_app)
quv_test(test_fc_node unit test_fc_node.cpp)
target_link_libraries(test_fc_node PRIVATE quv_fw_app quv_hal_loopback)
quv_test(test_fc_law_path unit test_fc_law_path.cpp)
target_link_libraries(test_fc_law_path PRIVATE quv_fw_app quv_hal_loopback)
quv_test(test_time_units unit test_time_units.cpp)
target_link_libraries(test_time_units PRIVATE quv_fw_app)
quv_test(test_boot_report unit test_boot_report.cpp)
target_link_libraries(test_boot_report PRIVATE quv_fw_app quv_hal_loopback)
# FcNode's GetNodeInfo and RestartNode; the version checked against the project's and git's own.
quv_test(test_fc_services unit test_fc_services.cpp)
target_link_libraries(test_fc_services PRIVATE quv_fw_app quv_hal_loopback)
target_compile_definitions(test_fc_services PRIVATE QUV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  QUV_PROJECT_VERSION_MAJOR=${PROJECT_VERSION_MAJOR} QUV_PROJECT_VERSION_MINOR=${PROJECT_VERSION_MINOR})
# The parameter table, and FcNode's GetSet and ExecuteOpcode over the loopback bus.
quv_test(test_fc_params unit test_fc_params.cpp)
target_link_libraries(test_fc_params PRIVATE quv_fw_app)
quv_test(test_fc_param_services unit test_fc_param_services.cpp)
target_link_libraries(test_fc_param_services PRIVATE quv_fw_app quv_hal_loopback)
# quv-fc's parameter file (host only).
quv_test(test_param_file unit test_param_file.cpp)
target_link_libraries(test_param_file PRIVATE quv_fc_param_file)
