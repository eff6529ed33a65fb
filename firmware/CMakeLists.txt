# The flight-controller app (target-independent) and one folder per target.
# quv_fw_app: the law and the allocation in float. quv_fw_app_fixed: the same sources with them
# in Q15.16 (QUV_FC_LAW_FIXED, fc_config.hpp), for MCUs without an FPU; public, since the
# FlightController's layout depends on it.
set(QUV_FW_APP_SOURCES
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
# The fixed-point app is built for the MCU images only (on the host, quv-sim --scalar flies the law).
set(QUV_FW_APPS quv_fw_app)
if(CMAKE_CROSSCOMPILING)
  list(APPEND QUV_FW_APPS quv_fw_app_fixed)
endif()
foreach(app ${QUV_FW_APPS})
  add_library(${app} STATIC ${QUV_FW_APP_SOURCES})
  target_include_directories(${app} PUBLIC app/include)
  target_link_libraries(${app} PUBLIC quv_control quv_dronecan quv_hal_node)
  target_compile_options(${app} PRIVATE -fno-exceptions -fno-rtti)
endforeach()
if(CMAKE_CROSSCOMPILING)
  target_compile_definitions(quv_fw_app_fixed PUBLIC QUV_FC_LAW_FIXED=1)
endif()

if(CMAKE_CROSSCOMPILING)
  add_subdirectory(cortex_m)
  add_subdirectory(stm32)
else()
  add_subdirectory(host)
endif()
