# Tests of the CAN joint-driver emulator (sim/can_emulator.cmake): the node logic without sockets,
# the node set driven through SYNC cycles with the real PhysicsWorld, fault injection.
if(TARGET sim_can_emulator AND TARGET sim_robot_fixture)  # the robot from the URDF reader
  sim_add_test(sim_can_emulator_test
    SOURCES test_can_emulator_drive.cpp test_can_emulator_nodeset.cpp
    LIBS sim_can_emulator sim_hal alloc_counter
    LABELS unit)
endif()

# End to end on real vcan (label vcan): a scripted master against the emulator process, inside
# User-Mode Linux when the host kernel has no vcan. One add_test (discovery would run the binary
# on the host).
if(TARGET hrp4-joint-emulator AND NOT CMAKE_CROSSCOMPILING)
  add_executable(test_can_emulator_vcan test_can_emulator_vcan.cpp)
  target_link_libraries(test_can_emulator_vcan PRIVATE hal_can_protocol hal_socketcan
                                                       GTest::gtest_main)
  target_compile_definitions(test_can_emulator_vcan PRIVATE
    HRP4_JOINT_EMULATOR="$<TARGET_FILE:hrp4-joint-emulator>")
  tool_target_options(test_can_emulator_vcan)
  add_dependencies(test_can_emulator_vcan hrp4-joint-emulator)
  add_test(NAME vcan_can_emulator
    COMMAND bash ${PROJECT_SOURCE_DIR}/toolchain/vcan-uml.sh --ifaces "vcan0 vcan1 vcan2 vcan3"
            --timeout 240 -- $<TARGET_FILE:test_can_emulator_vcan> --gtest_color=no)
  set_tests_properties(vcan_can_emulator PROPERTIES LABELS vcan TIMEOUT 300 COST 120)
  balance_test_programs(vcan test_can_emulator_vcan hrp4-joint-emulator)
endif()

# hrp4-joint-emulator's command line (label cli; driver: tests/firmware/run_controller.cmake):
# the shared conventions (cli/program_cli.hpp), every number checked, the deprecated spellings
# still accepted (the runs stop at exit 4: this machine has no such CAN interface).
if(TARGET hrp4-joint-emulator AND NOT CMAKE_CROSSCOMPILING)
  # emulator_cli_test(name RC code [ARGS a b ...] [STDERR regex] [STDOUT regex])
  function(emulator_cli_test name)
    cmake_parse_arguments(C "" "RC;STDERR;STDOUT" "ARGS" ${ARGN})
    string(JOIN "|" args ${C_ARGS})
    add_test(NAME cli_emulator_${name}
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hrp4-joint-emulator> "-DARGS=${args}"
        -DEXPECT_RC=${C_RC} "-DSTDERR_REGEX=${C_STDERR}" "-DSTDOUT_REGEX=${C_STDOUT}"
        -P ${PROJECT_SOURCE_DIR}/tests/firmware/run_controller.cmake)
    set_tests_properties(cli_emulator_${name} PROPERTIES LABELS cli)
  endfunction()
  balance_test_programs(cli hrp4-joint-emulator)
  emulator_cli_test(help RC 0 ARGS --help
    STDOUT "Usage: hrp4-joint-emulator.*--can-ifaces.*--scenario.*--servo-kp-per-effort.*Exit codes: 0 .*2 bad")
  emulator_cli_test(version RC 0 ARGS --version STDOUT "^hrp4-joint-emulator ${PROJECT_VERSION}\n$")
  # Before: --servo-stiffness abc was read as 0 (a rigid servo), silently.
  emulator_cli_test(bad_stiffness RC 2 ARGS --servo-stiffness abc
    STDERR "--servo-kp-per-effort 'abc': expected a number >= 0")
  emulator_cli_test(bad_table_offset RC 2 ARGS --table-top-offset 1x STDERR "--table-top-offset '1x'")
  emulator_cli_test(bad_lag RC 2 ARGS --lag-ms=nan STDERR "--lag-ms 'nan'")
  emulator_cli_test(bad_seed RC 2 ARGS --seed 12abc STDERR "--seed '12abc': expected an integer >= 0")
  emulator_cli_test(bad_cycles RC 2 ARGS --cycles=1.5 STDERR "--cycles '1.5'")
  emulator_cli_test(bad_delay RC 2 ARGS --response-delay-us 1000000 STDERR "--response-delay-us '1000000'")
  emulator_cli_test(bad_scenario RC 2 ARGS --scenario box-5kg STDERR "--scenario 'box-5kg': expected one of")
  emulator_cli_test(bad_fault_spec RC 2 ARGS --kill 9 STDERR "--kill '9'")
  emulator_cli_test(bad_ifaces RC 2 ARGS --can-ifaces "a b c" STDERR "--can-ifaces 'a b c'")
  emulator_cli_test(unknown_flag RC 2 ARGS --frobnicate STDERR "unknown option --frobnicate")
  emulator_cli_test(missing_value RC 2 ARGS --verbose --summary STDERR "--summary needs a value")
  emulator_cli_test(switch_with_value RC 2 ARGS --verbose=1 STDERR "--verbose takes no value")
  # Accepted (the kinematic bench: no physics world to build), then the buses do not open.
  emulator_cli_test(new_names RC 4
    ARGS --plant kinematic --can-ifaces=nope0,nope1,nope2,nope3 --scenario=push-light-box
         --servo-kp-per-effort 50 --drop 0:*%0.1 --drop 1:3@10 --seed 7
    STDERR "cannot open nope0")
  emulator_cli_test(deprecated_names RC 4
    ARGS --plant kinematic --ifaces "old0 old1 old2 old3" --iface0 first --scene box-7.5kg
         --servo-stiffness 50
    STDERR "cannot open first")
endif()
