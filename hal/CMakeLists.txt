# hal: the hardware abstraction the controller talks to (interface, lifecycle, command checks).
# Depends on none of our folders.
add_library(hal
  src/types.cpp
  src/lifecycle.cpp
)
target_include_directories(hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hal PUBLIC Eigen3::Eigen)
rt_target_options(hal)
