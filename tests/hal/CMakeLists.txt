# tests/hal: the DroneCAN codec against the golden vectors of the facts file, an independent
# reference bit packer, _Float16, and round-trip and state-machine properties; the service types
# and service transfers.
quv_test(test_dronecan unit
  test_dronecan_bits.cpp
  test_dronecan_float16.cpp
  test_dronecan_crc.cpp
  test_dronecan_signatures.cpp
  test_dronecan_can_id.cpp
  test_dronecan_transmit.cpp
  test_dronecan_receive.cpp
  test_dronecan_messages.cpp
  test_dronecan_compact_nav.cpp
  test_dronecan_service_types.cpp
  test_dronecan_service_signatures.cpp
  test_dronecan_service_transport.cpp
)
target_link_libraries(test_dronecan PRIVATE quv_dronecan quv_dronecan_dsdl)
# The signature test reads the project's .uavcan files at run time.
target_compile_definitions(test_dronecan PRIVATE QUV_DSDL_DIR="${PROJECT_SOURCE_DIR}/tools/dsdl")

# hal/node: DronecanNode serving requests and ToolDronecanNode sending them, on the loopback bus.
quv_test(test_dronecan_node unit test_dronecan_node.cpp)
target_link_libraries(test_dronecan_node PRIVATE quv_hal_node quv_hal_loopback)
