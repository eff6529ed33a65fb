# The command line as a user meets it: bad input gives a one-line error and a nonzero exit.
add_test(NAME cli.quv_sim_bad_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/quv_sim_bad_input.sh $<TARGET_FILE:quv-sim>)
add_test(NAME cli.quv_sim_outputs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/quv_sim_outputs.sh $<TARGET_FILE:quv-sim>)
add_test(NAME cli.quv_sim_campaign
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/quv_sim_campaign.sh $<TARGET_FILE:quv-sim>)
set_tests_properties(cli.quv_sim_bad_input cli.quv_sim_outputs cli.quv_sim_campaign PROPERTIES LABELS cli)
add_test(NAME cli.tools_bad_usage
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_bad_usage.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(cli.tools_bad_usage PROPERTIES LABELS cli)
