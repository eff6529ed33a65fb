add_executable(quv-fc quv_fc_main.cpp)
target_link_libraries(quv-fc PRIVATE quv_fw_app quv_hal_host_port quv_hal_candump quv_hal_posix quv_cli_support)
