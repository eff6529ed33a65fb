# libFuzzer targets (preset fuzz, QUV_FUZZ=ON): one executable per input format. The libraries
# are compiled with -fsanitize=fuzzer-no-link,address,undefined (the preset's flags); only the
# targets link libFuzzer's main. tools/fuzz.sh runs them; README.md says what each asserts.
function(quv_fuzz_target name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endfunction()

quv_fuzz_target(dronecan_receive quv_dronecan)
quv_fuzz_target(dronecan_messages quv_dronecan)
quv_fuzz_target(dronecan_services quv_dronecan)
quv_fuzz_target(fc_node quv_fw_app)
quv_fuzz_target(candump quv_hal_candump)
quv_fuzz_target(slcan quv_hal_slcan)
quv_fuzz_target(params_json quv_sim)
quv_fuzz_target(csv quv_sim)
