# Fault injection for tests and the simulated plant: host only.
add_library(quv_hal_faults STATIC src/fault_injection_port.cpp)
target_include_directories(quv_hal_faults PUBLIC include)
target_link_libraries(quv_hal_faults PUBLIC quv_hal_headers)
