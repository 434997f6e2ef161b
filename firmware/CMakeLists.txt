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
                        hrp4_description)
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

  # firmware_cli: the program's command line (parsed into a LoopConfig) and its JSON summary.
  # Not control-path code (run before / after the loop): tool flags.
  add_library(firmware_cli
    src/cli_options.cpp
    src/summary_json.cpp
  )
  target_include_directories(firmware_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(firmware_cli PUBLIC firmware_app firmware_scenario_file)
  tool_target_options(firmware_cli)

  # The command-line program (argument parsing and file-system setup: tool flags). --plots runs
  # the installed share/hrp4_balance/scripts/plot-log.py (hrp4/data_dir.hpp).
  add_executable(hrp4-controller src/main.cpp)
  target_link_libraries(hrp4-controller PRIVATE firmware_cli firmware_backend hal_can_protocol
                                                hrp4_data_path)
  tool_target_options(hrp4-controller)
endif()
