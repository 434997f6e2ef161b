# hal: the hardware abstraction the controller talks to (interface, lifecycle, command checks,
# the absolute-deadline timer of the hardware loop and of the wall-clock-paced simulation).
# Depends on none of our folders.
add_library(hal
  src/types.cpp
  src/lifecycle.cpp
  src/deadline_timer.cpp
)
target_include_directories(hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hal PUBLIC Eigen3::Eigen)
rt_target_options(hal)
