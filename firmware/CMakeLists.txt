# The flight-controller app (target-independent) and one folder per target.
add_library(quv_fw_app STATIC
  app/src/boot_report.cpp
  app/src/esc_monitor.cpp
  app/src/peer_monitor.cpp
  app/src/failsafe_cause.cpp
  app/src/text_line.cpp
  app/src/fc_config.cpp
  app/src/reference_source.cpp
  app/src/flight_controller.cpp
  app/src/fc_node.cpp
  app/src/nav_stamp_extender.cpp
  app/src/fc_node_services.cpp
  app/src/fc_node_params.cpp
  app/src/fc_params.cpp
  app/src/fc_version.cpp
  app/src/unique_id.cpp
)
include(app/fc_version.cmake)
target_include_directories(quv_fw_app PUBLIC app/include)
target_link_libraries(quv_fw_app PUBLIC quv_control quv_dronecan quv_hal_node)
target_compile_options(quv_fw_app PRIVATE -fno-exceptions -fno-rtti)

if(CMAKE_CROSSCOMPILING)
  add_subdirectory(cortex_m)
  add_subdirectory(stm32)
else()
  add_subdirectory(host)
endif()
