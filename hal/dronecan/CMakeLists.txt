# The DroneCAN (UAVCAN v0) codec: bit packing, CRCs and signatures, CAN IDs and tail bytes, frame
# splitting, the receive state machine, the message types and the service types. Pure code: no
# heap, no exceptions, no I/O, no globals, so the same sources build for the host and the MCU.
add_library(quv_dronecan STATIC
  src/float16.cpp
  src/bit_codec.cpp
  src/transmit.cpp
  src/receive.cpp
  src/receive_large.cpp
  src/messages/esc_raw_command.cpp
  src/messages/esc_status.cpp
  src/messages/node_status.cpp
  src/messages/quv_trajectory_setpoint.cpp
  src/messages/quv_trajectory_command.cpp
  src/messages/quv_arm_command.cpp
  src/messages/quv_navigation_state.cpp
  src/messages/quv_compact_navigation_state.cpp
  src/messages/log_message.cpp
  src/services/param_value.cpp
  src/services/get_node_info.cpp
  src/services/param_get_set.cpp
  src/services/param_execute_opcode.cpp
  src/services/restart_node.cpp
)
target_include_directories(quv_dronecan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quv_dronecan PUBLIC quv_hal_headers)
target_compile_options(quv_dronecan PRIVATE -fno-exceptions -fno-rtti)

# DSDL normalisation for signature checks: host tooling only, the firmware keeps the constants.
if(NOT CMAKE_CROSSCOMPILING)
  add_library(quv_dronecan_dsdl STATIC src/dsdl_normalize.cpp)
  target_link_libraries(quv_dronecan_dsdl PUBLIC quv_dronecan)
endif()
