# tests/control: unit tests of the control core, one executable per layer, registered with
# quv_test(<name> <label> <sources...>) from tests/CMakeLists.txt.
quv_test(test_scalar_math unit test_scalar_math.cpp)
quv_test(test_frames unit test_frames.cpp)
quv_test(test_reference unit test_reference.cpp)
quv_test(test_outer_law unit test_outer_law.cpp)
quv_test(test_flat_outer_law unit test_flat_outer_law.cpp)
quv_test(test_derivative_filter unit test_derivative_filter.cpp)
quv_test(test_vehicle_model unit test_vehicle_model.cpp)
quv_test(test_nitsmc unit test_nitsmc.cpp)
quv_test(test_backstepping unit test_backstepping.cpp)
quv_test(test_controller unit test_controller.cpp)
quv_test(test_allocation unit test_allocation.cpp)
quv_test(test_yaw_allocation unit test_yaw_allocation.cpp)
quv_test(test_rational_power unit test_rational_power.cpp)
quv_test(test_paper_defaults unit test_paper_defaults.cpp)
quv_test(test_portable_math unit test_portable_math.cpp)
quv_test(test_fixed unit test_fixed_point.cpp test_fixed_trig.cpp test_fixed_math.cpp test_fixed_power.cpp
                    test_fixed_law.cpp)
