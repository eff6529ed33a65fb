# quv-bench: Google Benchmark figures for the control step, the plant step, whole runs, and the
# bus (codec, lockstep step over the loopback bus). Built by the default build; not a test.
find_package(benchmark REQUIRED)
add_executable(quv_bench bench_main.cpp bench_bus.cpp)
target_link_libraries(quv_bench PRIVATE quv_sim quv_sim_node quv_fw_app quv_hal_loopback quv_hal_posix benchmark::benchmark)
set_target_properties(quv_bench PROPERTIES OUTPUT_NAME quv-bench)
# The loopback rig is shared with tests/hil/test_bus_in_the_loop.cpp.
target_include_directories(quv_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/hil)
