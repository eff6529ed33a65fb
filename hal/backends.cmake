# The host-side backends (included from hal/CMakeLists.txt).
add_subdirectory(${CMAKE_CURRENT_LIST_DIR}/loopback)
add_subdirectory(${CMAKE_CURRENT_LIST_DIR}/faults)
add_subdirectory(${CMAKE_CURRENT_LIST_DIR}/socketcan)
add_subdirectory(${CMAKE_CURRENT_LIST_DIR}/local_bus)
add_subdirectory(${CMAKE_CURRENT_LIST_DIR}/candump)
add_subdirectory(${CMAKE_CURRENT_LIST_DIR}/posix)
add_subdirectory(${CMAKE_CURRENT_LIST_DIR}/serial)
add_subdirectory(${CMAKE_CURRENT_LIST_DIR}/host_port)
