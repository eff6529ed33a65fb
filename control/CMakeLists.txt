# The control core: header-only templates on the scalar type, plus one translation unit that
# instantiates them for double and float so both are compiled (and warned about) in every build.
add_library(quv_control INTERFACE)
target_include_directories(quv_control INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quv_control INTERFACE Eigen3::Eigen)

add_library(quv_control_instances STATIC src/instantiate.cpp)
target_link_libraries(quv_control_instances PUBLIC quv_control)
target_compile_options(quv_control_instances PRIVATE -fno-exceptions -fno-rtti)
