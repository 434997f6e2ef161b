# hal_can_master: the CAN backend of the HAL: hal::can::CanRobotHal over four SocketCAN
# buses, CANopen / CiA 402 cyclic synchronous position, with its pure parts (per-cycle
# freshness, heartbeat consumer, SDO client, SI <-> wire conversions) in their own files.
add_library(hal_can_master
  src/can/feedback_tracker.cpp
  src/can/heartbeat_monitor.cpp
  src/can/sdo_client.cpp
  src/can/can_master_codec.cpp
  src/can/can_robot_hal.cpp
  src/can/can_robot_hal_configure.cpp
)
target_include_directories(hal_can_master PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hal_can_master PUBLIC hal hal_can_protocol hal_socketcan)
rt_target_options(hal_can_master)
