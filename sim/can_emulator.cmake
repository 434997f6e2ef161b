# The emulated HRP-4 CAN nodes (issue 5). sim_can_emulator: the pure node logic (CiA 402 drives,
# FT / IMU nodes, the node set on the four buses with the physics behind it, fault injection),
# frames in / frames out, no sockets. hrp4-joint-emulator: the executable that runs it on four
# SocketCAN interfaces.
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

if(NOT CMAKE_CROSSCOMPILING OR BALANCE_BUILD_TOOLS)
  # The program's command line (CLI11, program_cli) and JSON summary (nlohmann-json): tool
  # flags (both throw), in their own library so that main.cpp, which serves the buses, keeps
  # the real-time flags.
  include(${PROJECT_SOURCE_DIR}/cli/program_cli.cmake)
  find_package(nlohmann_json 3.2 REQUIRED)
  add_library(hrp4_joint_emulator_cli STATIC
    src/can_emulator/emulator_cli.cpp
    src/can_emulator/emulator_summary_json.cpp)
  target_link_libraries(hrp4_joint_emulator_cli PUBLIC sim_can_emulator
                        PRIVATE program_cli nlohmann_json::nlohmann_json hrp4_data_path)
  tool_target_options(hrp4_joint_emulator_cli)
  add_executable(hrp4-joint-emulator src/can_emulator/main.cpp)
  # hrp4_data_path: the robot description found at run time (models/include/hrp4/data_dir.hpp);
  # it also carries the half-sitting table (header-only, no wbc): hrp4/half_sitting.hpp.
  target_link_libraries(hrp4-joint-emulator PRIVATE hrp4_joint_emulator_cli sim_can_emulator
                        hal_socketcan hrp4_data_path)
  rt_target_options(hrp4-joint-emulator)
endif()
