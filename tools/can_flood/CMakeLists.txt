add_executable(quv-can-flood quv_can_flood_main.cpp)
target_link_libraries(quv-can-flood PRIVATE quv_dronecan quv_hal_host_port quv_hal_posix quv_cli_support)
