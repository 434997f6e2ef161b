# hal_can_protocol: the CANopen / CiA 402 protocol of the CAN backend (hal/can/PROTOCOL.md), pure
# encode / decode, state machines, the HRP-4 bus layout and its budget. No sockets: shared by the
# CAN master (hal/) and the emulated nodes (sim/). Depends on none of our libraries.
set(HAL_CAN_PROTOCOL_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/src/can/protocol_status.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/can/canopen.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/can/cia402.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/can/pdo.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/can/bus_layout.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/can/bus_budget.cpp
)
# Also used by tests/fuzz, which compiles these sources itself with clang and libFuzzer.
set(HAL_CAN_PROTOCOL_SOURCES ${HAL_CAN_PROTOCOL_SOURCES} PARENT_SCOPE)
set(HAL_CAN_PROTOCOL_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include PARENT_SCOPE)
add_library(hal_can_protocol ${HAL_CAN_PROTOCOL_SOURCES})
target_include_directories(hal_can_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
rt_target_options(hal_can_protocol)
