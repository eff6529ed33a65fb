add_library(quv_sim STATIC
  src/plant.cpp
  src/ocean_current.cpp
  src/nav_sensor.cpp
  src/scenario.cpp
  src/simulation.cpp
  src/metrics.cpp
  src/params_json.cpp
  src/outer_law_names.cpp
  src/law_scalar_names.cpp
  src/yaw_options.cpp
  src/run_output.cpp
  src/replay.cpp
  src/csv_columns.cpp
  src/csv_writer.cpp
  src/paper_report.cpp
  src/thrusters.cpp
  src/actuated_plant.cpp
  src/model_draw.cpp
  src/campaign.cpp
  src/campaign_json.cpp
  src/campaign_summary.cpp
)
target_include_directories(quv_sim PUBLIC include)
target_link_libraries(quv_sim PUBLIC quv_control quv_hal_faults Eigen3::Eigen nlohmann_json::nlohmann_json)

add_executable(quv-sim app/quv_sim_main.cpp app/campaign_command.cpp app/plots.cpp)
target_link_libraries(quv-sim PRIVATE quv_sim quv_cli_support)
target_compile_definitions(quv-sim PRIVATE QUV_PLOT_DIR="${PROJECT_SOURCE_DIR}/tools/plot")

# The plant as a bus node (host-in-the-loop).
add_library(quv_sim_node STATIC src/plant_node.cpp)
target_link_libraries(quv_sim_node PUBLIC quv_sim quv_hal_node quv_hal_faults)

add_executable(quv-plant app/quv_plant_main.cpp)
target_link_libraries(quv-plant PRIVATE quv_sim_node quv_hal_host_port quv_hal_candump quv_hal_posix quv_cli_support)
