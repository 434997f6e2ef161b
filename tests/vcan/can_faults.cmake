# Faults injected on the real bus, detected by the controller (label vcan): eight short runs in
# two tests of four (one User-Mode Linux boot each; the guest has one CPU, so ctest -j2 runs the
# two halves at once): the feedback-loss faults, and the frame / drive faults.
find_package(Python3 COMPONENTS Interpreter)
if(TARGET hrp4-controller AND TARGET hrp4-joint-emulator AND Python3_Interpreter_FOUND)
  foreach(_group "lost|drop delay kill ft_drop" "frames|duplicate corrupt drive_fault flood")
    string(REPLACE "|" ";" _group "${_group}")
    list(GET _group 0 _name)
    list(GET _group 1 _cases)
    separate_arguments(_cases)
    # run_can_faults.sh boots the guest (toolchain/vcan-uml.sh) for the runs, checks on the host.
    add_test(NAME vcan_controller_faults_${_name}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_can_faults.sh
              ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/faults_${_name}
              ${_cases})
    # COST: seconds (measured 61-83 s of wall per test under load 6-10, 9 s of CPU per case).
    set_tests_properties(vcan_controller_faults_${_name} PROPERTIES LABELS vcan TIMEOUT 1800
                         COST 80)
  endforeach()
  balance_test_programs(vcan hrp4-controller hrp4-joint-emulator)
endif()
