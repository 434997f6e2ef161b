# firmware/: the control loop's logging (ring, CSV writer, plot script).
balance_add_test(test_log_ring SOURCES test_log_ring.cpp
  LIBS firmware_log alloc_counter Threads::Threads LABELS unit)
balance_add_test(test_log_writer SOURCES test_log_writer.cpp
  LIBS firmware_log alloc_counter LABELS unit)
balance_add_test(test_log_plot SOURCES test_log_plot.cpp LIBS firmware_log LABELS unit)
balance_add_test(test_snapshot_outline SOURCES test_snapshot_outline.cpp LIBS firmware_log
  LABELS unit)
include(${CMAKE_CURRENT_SOURCE_DIR}/estimator.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/monitor.cmake)
# The control loop (firmware_app) on the simulation backend (firmware_backend).
if(TARGET firmware_app)
  # Whole scenarios in closed loop with the simulator (tens of seconds each): not in the
  # sanitizer and cross stages of scripts/test.sh (label slow).
  # COST: seconds per test case on an idle machine (about 1 s per simulated second).
  balance_add_test(test_scenario SOURCES test_scenario.cpp LIBS firmware_backend sim_robot_fixture
    firmware_scenario_file LABELS unit slow
    COST 15)
  balance_add_test(test_box_push SOURCES test_box_push.cpp LIBS firmware_backend alloc_counter
    firmware_scenario_file
    LABELS unit slow COST 25)
  balance_add_test(test_faults SOURCES test_faults.cpp LIBS firmware_backend
    firmware_scenario_file LABELS unit slow
    COST 15)
endif()

if(TARGET firmware_app)
  balance_add_test(test_perturbation SOURCES test_perturbation.cpp LIBS firmware_app LABELS unit)
endif()

# hrp4-controller's command line and JSON summary (firmware_cli).
if(TARGET firmware_cli)
  balance_add_test(test_cli_options SOURCES test_cli_options.cpp LIBS firmware_cli program_cli
    LABELS unit)
  # The scenario file reader against the shipped files (share/hrp4_balance/scenarios).
  balance_add_test(test_scenario_file SOURCES test_scenario_file.cpp
    LIBS firmware_scenario_file nlohmann_json::nlohmann_json LABELS unit)
  # Parsed back by nlohmann::json (independent, strict); it is also what balance-region uses.
  find_package(nlohmann_json 3.2 QUIET)
  if(nlohmann_json_FOUND)
    balance_add_test(test_summary_json SOURCES test_summary_json.cpp
      LIBS firmware_cli nlohmann_json::nlohmann_json LABELS unit)
  else()
    message(STATUS "nlohmann_json not found: test_summary_json not built")
  endif()
endif()

# The real hrp4-controller (label cli; driver: run_controller.cmake). Runs stay at 1 s of
# controller time (200 ticks); the summary is checked by Python's json module.
if(TARGET hrp4-controller)
  find_package(Python3 COMPONENTS Interpreter)
  set(CTRL_OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_controller)
  # controller_cli_test(name RC code [WORK dir] [ARGS a b ...] [STDERR regex] [STDOUT regex]
  #                     [CHECK cmd args ...])
  function(controller_cli_test name)
    cmake_parse_arguments(C "" "RC;WORK;STDERR;STDOUT" "ARGS;CHECK" ${ARGN})
    string(JOIN "|" args ${C_ARGS})
    string(JOIN "|" check ${C_CHECK})
    add_test(NAME cli_controller_${name}
      COMMAND ${CMAKE_COMMAND}
        -DEXE=$<TARGET_FILE:hrp4-controller>
        "-DARGS=${args}"
        -DEXPECT_RC=${C_RC}
        "-DWORK_DIR=${C_WORK}"
        "-DSTDERR_REGEX=${C_STDERR}"
        "-DSTDOUT_REGEX=${C_STDOUT}"
        "-DCHECK=${check}"
        -P ${CMAKE_CURRENT_SOURCE_DIR}/run_controller.cmake)
    set_tests_properties(cli_controller_${name} PROPERTIES LABELS cli)
  endfunction()
  balance_test_programs(cli hrp4-controller)

  if(Python3_Interpreter_FOUND)
    set(work ${CTRL_OUT}/force_regulation)
    controller_cli_test(force_regulation_summary RC 0 WORK ${work}
      ARGS --scenario force-regulation --duration-s 1 --log ${work} --summary ${work}/s.json
           --plots
      STDOUT "outcome +completed.*realtime .*summary +${work}/s.json"
      CHECK ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_controller_summary.py
            ${work}/s.json --scenario force-regulation --ticks 200 --log-dir ${work} --plots)
    # JVRC-1 from its robot folder (--robot, models/jvrc1) in closed loop: it stands, puts its
    # right palm on the (85 cm) table and regulates 50 N (the guarded descent, the ramp in, the
    # hold and the cosine's start: 8.5 s, 1700 ticks, about 15 s of CPU). No fall, exit 0, force
    # RMS error <= 2 N (the issue's target; 1.75 N measured since the palm touches at 2 cm/s
    # rather than at rest on the planned table: 0.83 N before). Label slow.
    set(work ${CTRL_OUT}/jvrc1_force_regulation)
    controller_cli_test(jvrc1_force_regulation RC 0 WORK ${work}
      ARGS --robot models/jvrc1 --scenario force-regulation --duration-s 8.5 --log ${work}
           --summary ${work}/s.json
      STDOUT "outcome +completed after 1700 ticks.*fell +no"
      CHECK ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_controller_summary.py
            ${work}/s.json --scenario force-regulation --ticks 1700 --log-dir ${work}
            --max-right-force-rms-N 2.0)
    set_tests_properties(cli_controller_jvrc1_force_regulation PROPERTIES LABELS "cli:slow"
                         COST 15)
    balance_test_programs(cli:slow hrp4-controller)
  endif()
  if(Python3_Interpreter_FOUND)
    # Ctrl-C and SIGTERM end a run between two ticks: exit 130 / 143, the summary written
    # (outcome interrupted), every tick in the flushed log. About 1 s of simulation each.
    foreach(sig SIGINT SIGTERM)
      add_test(NAME cli_controller_interrupt_${sig}
        COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_interrupt.py
                $<TARGET_FILE:hrp4-controller> ${CTRL_OUT}/interrupt_${sig} ${sig})
      set_tests_properties(cli_controller_interrupt_${sig} PROPERTIES LABELS cli)
    endforeach()
    # --log-format plotjuggler: a plain CSV, enums as names (0.25 s of controller time).
    set(work ${CTRL_OUT}/plotjuggler)
    controller_cli_test(plotjuggler_log RC 0 WORK ${work}
      ARGS --scenario force-regulation --duration-s 0.25 --log ${work} --log-format=plotjuggler
      CHECK ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_plotjuggler_log.py
            ${work}/force-regulation.csv 50)
    # A detected fault (the table 10 cm lower than the script expects, beyond the guarded
    # descent's search: the right palm never meets it): the safe behaviour runs to its end,
    # exit 1, the summary says why. About 15 s of simulation: label slow.
    set(work ${CTRL_OUT}/detected_fault)
    controller_cli_test(detected_fault RC 1 WORK ${work}
      ARGS --scenario force-regulation --table-top-offset -0.10 --log ${work}
           --summary ${work}/s.json
      STDOUT "outcome +safe stop after a detected fault.*summary +${work}/s.json"
      CHECK ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_fault_summary.py
            ${work}/s.json contact_not_found)
    set_tests_properties(cli_controller_detected_fault PROPERTIES LABELS "cli;slow")
  endif()
  # Randomized worlds (--perturb, scripts/perturb-sweep.py for the full sweep): 3 seeds of each
  # scenario, cut short in the first hold (force-regulation, 10 s) or after the push (box
  # scenarios, 20.5 s) to stay cheap; no fall, no QP failure, the CoM in the region, no safe
  # stop (these seeds' tables are 3.2 cm lower to 0.7 cm higher, one box 1.5 cm farther: the
  # guarded descents find them), and the box pushed at least 10 cm. Label closed-loop (about 3
  # CPU-minutes in all).
  if(Python3_Interpreter_FOUND)
    foreach(_scenario force-regulation push-box push-light-box)
      set(_duration 20.5)
      set(_box --min-box-m 0.10)
      if(_scenario STREQUAL "force-regulation")
        set(_duration 10)
        set(_box)
      endif()
      foreach(_seed 1 2 3)
        set(work ${CTRL_OUT}/perturb-${_scenario}-${_seed})
        controller_cli_test(perturb_${_scenario}_${_seed} RC 0 WORK ${work}
          ARGS --scenario ${_scenario} --perturb ${_seed} --duration-s ${_duration} --log ${work}
               --summary ${work}/s.json
          STDOUT "perturb +seed ${_seed}:"
          CHECK ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_perturbed_run.py
                ${work}/s.json --seed ${_seed} --completed ${_box})
        set_tests_properties(cli_controller_perturb_${_scenario}_${_seed} PROPERTIES
          LABELS closed-loop)
      endforeach()
    endforeach()
  endif()
  # The soak script (scripts/soak.py; its 10-minute form is the script's default) on a short
  # span: each scenario twice in one process (--repeat 2), cut at 0.5 s, the three processes
  # side by side; memory, estimator, deadline, log and run-to-run sameness checks. About 4 s of
  # CPU: label soak, in the default run.
  if(Python3_Interpreter_FOUND)
    add_test(NAME soak_short
      COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/soak.py
              --controller $<TARGET_FILE:hrp4-controller> --sim-s 3 --run-s 0.5 --parallel
              --out ${CTRL_OUT}/soak)
    set_tests_properties(soak_short PROPERTIES LABELS soak TIMEOUT 300)
    balance_test_programs(soak hrp4-controller)
  endif()
  controller_cli_test(backend_can RC 1 WORK ${CTRL_OUT}/can
    ARGS --backend can --scenario 1 --duration-s 1 --log ${CTRL_OUT}/can
    STDERR "HAL \\(can backend\\) configure: ")
  controller_cli_test(help RC 0 ARGS --help STDOUT "Usage: hrp4-controller.*--no-com-admittance")
  # The CAN budget table (the numbers are checked against a bit-level oracle in test_can_bus_budget).
  controller_cli_test(bus_budget RC 0 ARGS --bus-budget
    STDOUT "bus 0.*SYNC.*drive RPDO1.*drive TPDO1.*FT TPDO1.*load [0-9.]+ % \\(budget 60 %\\).*bus 3.*IMU TPDO1")
  controller_cli_test(unknown_flag RC 2 ARGS --scenario 1 --frobnicate
    STDERR "unknown option --frobnicate")
  controller_cli_test(bad_scenario RC 2 ARGS --scenario 4 STDERR "--scenario '4'")
  controller_cli_test(bad_scenario_file RC 2
    ARGS --scenario ${CMAKE_CURRENT_SOURCE_DIR}/../fuzz/corpus-scenario/negative-friction.json
    STDERR "negative-friction.json: settings.friction: expected a number > 0")
  controller_cli_test(bad_perturb_seed RC 2 ARGS --perturb -1 STDERR "--perturb '-1'")
  controller_cli_test(bad_number RC 2 ARGS --duration-s 1s STDERR "--duration-s '1s'")
  controller_cli_test(missing_value RC 2 ARGS --scenario 1 --log STDERR "--log needs a value")
  controller_cli_test(version RC 0 ARGS --version STDOUT "^hrp4-controller ${PROJECT_VERSION}\n$")
  controller_cli_test(help_exit_codes RC 0 ARGS --help
    STDOUT "Exit codes: 0 .*1 a fault.*2 bad arguments.*130 interrupted by SIGINT, 143 by SIGTERM")
  controller_cli_test(bad_servo_number RC 2 ARGS --servo-kp-per-effort abc
    STDERR "--servo-kp-per-effort 'abc': expected a number >= 0")
  controller_cli_test(switch_with_value RC 2 ARGS --realtime=yes STDERR "--realtime takes no value")
  controller_cli_test(equals_value RC 2 ARGS --scenario=9 STDERR "--scenario '9'")
  # --robot (models/README.md): a folder that does not load, and a robot the CAN bus layout does
  # not cover, are bad arguments, refused before any run.
  controller_cli_test(robot_missing RC 2 ARGS --robot ${CTRL_OUT}/no-such-robot
    STDERR "not a robot folder")
  controller_cli_test(robot_can_unsupported RC 2 ARGS --backend can --robot jvrc1 --duration-s 1
    STDERR "robot 'jvrc1' is not supported over CAN")
  # Checked before the run: no wasted simulation.
  controller_cli_test(unwritable_summary RC 2 WORK ${CTRL_OUT}/unwritable
    ARGS --duration-s 1 --log ${CTRL_OUT}/unwritable --summary ${CTRL_OUT}/unwritable/no/s.json
    STDERR "--summary .*/no/s.json")
endif()
