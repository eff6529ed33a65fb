# quv-bench: Google Benchmark figures for the control step, the plant step and whole runs.
# Built by the default build; not a test.
find_package(benchmark REQUIRED)
add_executable(quv_bench bench_main.cpp)
target_link_libraries(quv_bench PRIVATE quv_sim benchmark::benchmark)
set_target_properties(quv_bench PROPERTIES OUTPUT_NAME quv-bench)
