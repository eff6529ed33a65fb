# tests/sim_host: the plant, RK4, scenarios and the closed-loop runner, each against an
# independent expectation (hand-written equations, closed forms, finite differences).
quv_test(test_sim_host unit
  test_plant.cpp
  test_scenario.cpp
  test_simulation.cpp
)
quv_test(test_thrusters unit test_thrusters.cpp)
