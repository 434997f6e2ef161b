# Scenario 2 over the CAN bus against the same scenario in-process (label vcan, ~6 min: the bus
# run is lock-step in User-Mode Linux, whose system calls cost ~80 us each).
find_package(Python3 COMPONENTS Interpreter)
if(TARGET hrp4-controller AND TARGET hrp4-joint-emulator AND Python3_Interpreter_FOUND)
  add_test(NAME vcan_scenario_push_box
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_can_scenario.sh ${PROJECT_SOURCE_DIR}
            ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/scenario_push_box push-box)
  set_tests_properties(vcan_scenario_push_box PROPERTIES LABELS vcan TIMEOUT 1800 COST 360)
  balance_test_programs(vcan hrp4-controller hrp4-joint-emulator)
endif()
