# hal/: the interfaces the app needs (CanFrame, CanPort, Clock), the DroneCAN codec, and one
# folder per backend as they arrive.
add_library(quv_hal_headers INTERFACE)
target_include_directories(quv_hal_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

add_subdirectory(dronecan)
include(backends.cmake)
