# The emulated HRP-4 CAN nodes. sim_can_emulator: the pure node logic (CiA 402 drives,
# FT / IMU nodes, the node set on the four buses with the physics behind it, fault injection),
# frames in / frames out, no sockets. The executable that runs it on four SocketCAN interfaces,
# hrp4-joint-emulator, is built in firmware/ (it reads the URDF with wbc's reader).
add_library(sim_can_emulator
  src/can_emulator/node_comm.cpp
  src/can_emulator/emulated_drive.cpp
  src/can_emulator/emulated_sensor_nodes.cpp
  src/can_emulator/fault_injection.cpp
  src/can_emulator/emulator.cpp
)
target_include_directories(sim_can_emulator PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                   $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sim_can_emulator PUBLIC sim_physics hal_can_protocol)
rt_target_options(sim_can_emulator)
