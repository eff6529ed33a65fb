add_executable(quv-cmd quv_cmd_main.cpp bus_link.cpp node_queries.cpp param_commands.cpp)
target_link_libraries(quv-cmd PRIVATE quv_sim quv_fw_app quv_fc_param_file quv_hal_node quv_hal_host_port quv_hal_posix quv_cli_support)
