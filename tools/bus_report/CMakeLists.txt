add_executable(quv-bus-report quv_bus_report.cpp)
target_link_libraries(quv-bus-report PRIVATE quv_dronecan quv_cli_support)
