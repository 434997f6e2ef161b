# hal_can_protocol: the CANopen / CiA 402 protocol of the CAN backend (hal/can/PROTOCOL.md), pure
# encode / decode, state machines, the HRP-4 bus layout and its budget. No sockets: shared by the
# CAN master (hal/) and the emulated nodes (sim/). Depends on none of our libraries.
set(HAL_CAN_PROTOCOL_SOURCES
  src/can/protocol_status.cpp
  src/can/canopen.cpp
  src/can/cia402.cpp
  src/can/pdo.cpp
  src/can/bus_layout.cpp
  src/can/bus_budget.cpp
)
# Also used by tests/fuzz, which compiles these sources itself with clang and libFuzzer (hence
# absolute paths there).
list(TRANSFORM HAL_CAN_PROTOCOL_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/
     OUTPUT_VARIABLE _hal_can_protocol_paths)
set(HAL_CAN_PROTOCOL_SOURCES ${_hal_can_protocol_paths} PARENT_SCOPE)
set(HAL_CAN_PROTOCOL_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include PARENT_SCOPE)
add_library(hal_can_protocol ${HAL_CAN_PROTOCOL_SOURCES})
target_include_directories(hal_can_protocol PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                   $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
rt_target_options(hal_can_protocol)
