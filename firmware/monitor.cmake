# firmware_monitor: the input monitor (hal::Readings, contact forces and the QP's outcome ->
# the first fault of the tick, see input_monitor.hpp). Called by the control thread every tick:
# real-time flags, no allocation.
add_library(firmware_monitor
  src/input_monitor.cpp
)
target_include_directories(firmware_monitor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(firmware_monitor PUBLIC hal)
rt_target_options(firmware_monitor)
