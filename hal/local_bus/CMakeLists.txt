# A CAN bus between the processes of one host over Unix seqpacket sockets in a bus folder: no
# kernel CAN, no network address (README.md).
add_library(quv_hal_local_bus STATIC
  src/local_bus_dir.cpp
  src/local_bus_wire.cpp
  src/local_bus_port.cpp
)
target_include_directories(quv_hal_local_bus PUBLIC include)
target_link_libraries(quv_hal_local_bus PUBLIC quv_hal_headers)
