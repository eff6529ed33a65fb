# tests/closed_loop: registered with quv_test(<name> <label> <sources...>)
