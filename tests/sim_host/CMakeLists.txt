# tests/sim_host: the plant, RK4, scenarios and the closed-loop runner, each against an
# independent expectation (hand-written equations, closed forms, finite differences).
quv_test(test_sim_host unit
  test_plant.cpp
  test_ocean_current.cpp
  test_nav_sensor.cpp
  test_scenario.cpp
  test_simulation.cpp
)
quv_test(test_thrusters unit test_thrusters.cpp)
quv_test(test_yaw unit test_yaw.cpp)

# The public functions of sim_host one by one, each against values worked out in the test.
quv_test(test_metrics unit test_metrics.cpp)
quv_test(test_campaign_summary unit test_campaign_summary.cpp)
quv_test(test_csv_columns unit test_csv_columns.cpp)
quv_test(test_csv_writer unit test_csv_writer.cpp)
quv_test(test_replay unit test_replay.cpp)
quv_test(test_run_output unit test_run_output.cpp)
quv_test(test_params_json unit test_params_json.cpp)
target_compile_definitions(test_params_json PRIVATE QUV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
quv_test(test_actuated_plant unit test_actuated_plant.cpp)
quv_test(test_plant_node unit test_plant_node.cpp)
target_link_libraries(test_plant_node PRIVATE quv_sim_node quv_hal_loopback)
quv_test(test_paper_report unit test_paper_report.cpp)
target_compile_definitions(test_paper_report PRIVATE QUV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
