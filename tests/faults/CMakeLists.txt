# tests/faults (label faults): every fault of the catalogue injected into a flight over the
# loopback bus (FaultInjectionPort on the links, the plant's ESC and sensor faults), each seeded.
quv_test(test_faults faults test_faults.cpp)
target_link_libraries(test_faults PRIVATE quv_fw_app quv_sim_node quv_hal_loopback quv_hal_posix)
