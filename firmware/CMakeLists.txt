# firmware: the 5 ms control loop (the only folder that chooses a HAL backend).

# --- Logging --------------------------------------------------------------------------------
# firmware_log: per-tick records and region snapshots (POD), the SPSC ring the control thread
# pushes them into (wait-free, no allocation), and the CSV writer thread (allocates in start()
# only). Real-time flags for all of it: the control thread calls push().
add_library(firmware_log
  src/log_writer.cpp
)
target_include_directories(firmware_log PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(firmware_log PUBLIC Threads::Threads)
rt_target_options(firmware_log)
include(${CMAKE_CURRENT_SOURCE_DIR}/estimator.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/monitor.cmake)

# --- The simulator's robot from the URDF reader ----------------------------------------------
# firmware_sim_robot: sim::RobotDescription from wbc's URDF document (sim/ reads no file and
# knows nothing of wbc/: the program level joins them). Configure time only.
if(TARGET sim_physics AND TARGET wbc_loaders)
  add_library(firmware_sim_robot src/sim_robot_description.cpp)
  target_include_directories(firmware_sim_robot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(firmware_sim_robot PUBLIC sim_physics wbc_loaders)
  rt_target_options(firmware_sim_robot)
endif()

# hrp4-joint-emulator: the emulated CAN nodes (sim/can_emulator.cmake) on four SocketCAN
# interfaces, the robot read with wbc's URDF reader. hrp4_data_path: the robot description found
# at run time (models/include/hrp4/data_dir.hpp); it also carries the half-sitting table
# (header-only, no wbc): hrp4/half_sitting.hpp.
if(TARGET sim_can_emulator AND TARGET firmware_sim_robot AND
   (NOT CMAKE_CROSSCOMPILING OR BALANCE_BUILD_TOOLS))
  # The program's command line (CLI11, program_cli) and JSON summary (nlohmann-json): tool
  # flags (both throw), in their own library so that the main file, which serves the buses,
  # keeps the real-time flags.
  include(${PROJECT_SOURCE_DIR}/cli/program_cli.cmake)
  find_package(nlohmann_json 3.2 REQUIRED)
  add_library(hrp4_joint_emulator_cli STATIC
    src/joint_emulator/emulator_cli.cpp
    src/joint_emulator/emulator_summary_json.cpp)
  target_include_directories(hrp4_joint_emulator_cli PUBLIC
                             ${CMAKE_CURRENT_SOURCE_DIR}/src/joint_emulator)
  target_link_libraries(hrp4_joint_emulator_cli PUBLIC sim_can_emulator
                        PRIVATE program_cli nlohmann_json::nlohmann_json hrp4_data_path)
  tool_target_options(hrp4_joint_emulator_cli)
  add_executable(hrp4-joint-emulator src/joint_emulator_main.cpp)
  target_link_libraries(hrp4-joint-emulator PRIVATE hrp4_joint_emulator_cli sim_can_emulator
                        hal_socketcan hrp4_data_path firmware_sim_robot)
  rt_target_options(hrp4-joint-emulator)
endif()

# --- Control loop -----------------------------------------------------------------------------
# firmware_app: the paper's scenarios (FSM), the control step (read -> estimate -> scenario ->
# region -> QP -> write), its log record and summary, and the 5 ms loop over any hal::RobotHal
# (BackendPorts: it links no concrete backend). Real-time flags: the step runs in the control
# thread (configure/activate/finish allocate, tick() does not).
if(TARGET sim_hal AND TARGET hrp4_description)
  add_library(firmware_app
    src/task_set.cpp
    src/scenario_com.cpp
    src/scenario_safe.cpp
    src/scenario.cpp
    src/perturbation.cpp
    src/robot_model.cpp
    src/region_updater.cpp
    src/control_step.cpp
    src/tick_record.cpp
    src/loop_summary.cpp
    src/ground_truth.cpp
    src/control_loop.cpp
  )
  target_include_directories(firmware_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(firmware_app PUBLIC firmware_estimator firmware_log firmware_monitor hal
                        hrp4_description wbc balance Threads::Threads)
  rt_target_options(firmware_app)

  # firmware_backend: the backend factory (backend_factory.hpp), the one firmware library that
  # names the concrete backends: the ODE simulation (sim_hal) and the CAN master
  # (hal_can_master). Linked by the program and the closed-loop tests only.
  add_library(firmware_backend src/backend_factory.cpp)
  target_include_directories(firmware_backend PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(firmware_backend PUBLIC firmware_app sim_hal hal_can_master
                        hrp4_description firmware_sim_robot)
  rt_target_options(firmware_backend)

  # firmware_scenario_file: the scenario files (JSON, nlohmann-json) read into a
  # ScenarioScript at configure time; the shipped ones are scenarios/*.json, installed and
  # mirrored under share/hrp4_balance/scenarios (cmake/install.cmake). Tool flags.
  find_package(nlohmann_json 3.2 REQUIRED)
  add_library(firmware_scenario_file src/scenario_file.cpp)
  target_include_directories(firmware_scenario_file PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(firmware_scenario_file PUBLIC wbc balance hrp4_data_path
                        PRIVATE nlohmann_json::nlohmann_json)
  tool_target_options(firmware_scenario_file)

  # firmware_cli: the program's command line (parsed into a LoopConfig, CLI11 through
  # program_cli) and its JSON summary. Not control-path code (run before / after the loop): tool
  # flags (exceptions: CLI11 and nlohmann-json throw).
  include(${PROJECT_SOURCE_DIR}/cli/program_cli.cmake)
  add_library(firmware_cli
    src/cli_options.cpp
    src/summary_json.cpp
  )
  target_include_directories(firmware_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(firmware_cli PUBLIC firmware_app firmware_scenario_file PRIVATE program_cli
                        nlohmann_json::nlohmann_json)
  tool_target_options(firmware_cli)

  # The command-line program (argument parsing and file-system setup: tool flags). --plots runs
  # the installed share/hrp4_balance/scripts/plot-log.py (hrp4/data_dir.hpp).
  add_executable(hrp4-controller src/main.cpp)
  target_link_libraries(hrp4-controller PRIVATE firmware_cli firmware_backend hal_can_protocol
                                                hrp4_data_path)
  tool_target_options(hrp4-controller)
endif()
