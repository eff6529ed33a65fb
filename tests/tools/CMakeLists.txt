# tests/tools: the pieces of the user-facing tools that have logic of their own.
quv_test(test_can_hub unit test_can_hub.cpp)
target_link_libraries(test_can_hub PRIVATE quv_can_hub)

# The Python reference implementation against quv-sim (a few simulated seconds; skipped without numpy).
add_test(NAME tools.python_reference_matches
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python_reference_matches.sh $<TARGET_FILE:quv-sim> ${PROJECT_SOURCE_DIR})
set_tests_properties(tools.python_reference_matches PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
