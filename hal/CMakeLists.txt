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

# The CAN backend (issue 5): the CANopen / CiA 402 protocol (pure encode / decode, state
# machines, bus layout and budget) and the SocketCAN bus and master. Each part in its own file.
foreach(_part can_protocol socketcan can_master)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_part}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${_part}.cmake)
  endif()
endforeach()
