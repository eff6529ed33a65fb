# open_can_port(): the --can argument of the host programs, SocketCAN, the local bus or SLCAN
# (serial device, Unix socket, TCP), behind one HostCanPort.
add_library(quv_hal_host_port STATIC
  src/can_port_spec.cpp
  src/host_can_port.cpp
)
target_include_directories(quv_hal_host_port PUBLIC include)
target_link_libraries(quv_hal_host_port PUBLIC quv_hal_headers PRIVATE quv_hal_slcan quv_hal_serial quv_hal_socketcan quv_hal_local_bus
                      quv_hal_posix)
