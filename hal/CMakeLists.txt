# hal: the hardware abstraction the controller talks to (interface, lifecycle, command checks,
# the absolute-deadline timer of the hardware loop and of the wall-clock-paced simulation).
# Depends on none of our folders.
add_library(hal
  src/types.cpp
  src/lifecycle.cpp
  src/deadline_timer.cpp
)
target_include_directories(hal PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hal PUBLIC Eigen3::Eigen)
rt_target_options(hal)

# The CAN backend: the CANopen / CiA 402 protocol (pure encode / decode, state
# machines, bus layout and budget) and the SocketCAN bus and master. Each part in its own file.
include(${CMAKE_CURRENT_SOURCE_DIR}/can_protocol.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/socketcan.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/can_master.cmake)
