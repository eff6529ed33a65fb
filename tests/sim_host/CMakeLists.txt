# tests/sim_host: registered with quv_test(<name> <label> <sources...>)
