# The independent DroneCAN log checker (tools/dronecan/check_candump.py), standard-library Python.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME dronecan_log.check_candump
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_check_candump.py)
set_tests_properties(dronecan_log.check_candump PROPERTIES LABELS unit)
