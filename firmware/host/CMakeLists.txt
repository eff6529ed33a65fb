# quv-fc: the flight-controller app on Linux. Its parameter file is a library of its own, for tests.
add_library(quv_fc_param_file STATIC param_file.cpp)
target_include_directories(quv_fc_param_file PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quv_fc_param_file PUBLIC quv_fw_app PRIVATE nlohmann_json::nlohmann_json)

add_executable(quv-fc quv_fc_main.cpp)
target_link_libraries(quv-fc PRIVATE quv_fw_app quv_fc_param_file quv_hal_host_port quv_hal_candump quv_hal_posix quv_cli_support)
