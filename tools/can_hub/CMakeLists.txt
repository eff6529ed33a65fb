add_library(quv_can_hub STATIC can_hub.cpp)
target_include_directories(quv_can_hub PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quv_can_hub PUBLIC quv_hal_headers)

add_executable(quv-can-hub quv_can_hub_main.cpp)
target_link_libraries(quv-can-hub PRIVATE quv_can_hub quv_hal_host_port quv_hal_slcan quv_hal_serial quv_hal_candump
                      quv_hal_posix quv_cli_support)
