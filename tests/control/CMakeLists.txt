# tests/control: registered with quv_test(<name> <label> <sources...>)
