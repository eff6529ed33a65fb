# The conventions every command-line program shares: exit status 2 for bad usage, NaN-proof
# number checks, standard output checked at exit.
add_library(quv_cli_support STATIC src/cli_support.cpp)
target_include_directories(quv_cli_support PUBLIC include)
target_link_libraries(quv_cli_support PUBLIC CLI11::CLI11)
