# quv-fixed-replay: the fixed-point law beside the double one on recorded runs (docs/fixed_point.md).
add_executable(quv_fixed_replay fixed_replay.cpp)
target_link_libraries(quv_fixed_replay PRIVATE quv_sim)
set_target_properties(quv_fixed_replay PROPERTIES OUTPUT_NAME quv-fixed-replay)
