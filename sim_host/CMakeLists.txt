add_library(quv_sim STATIC
  src/plant.cpp
  src/scenario.cpp
  src/simulation.cpp
  src/metrics.cpp
)
target_include_directories(quv_sim PUBLIC include)
target_link_libraries(quv_sim PUBLIC quv_control Eigen3::Eigen)
