# tests/cli: registered with quv_test(<name> <label> <sources...>)
