# Faults injected on the real bus, detected by the controller (label vcan; one UML boot, eight
# short runs).
find_package(Python3 COMPONENTS Interpreter)
if(TARGET hrp4-controller AND TARGET hrp4-joint-emulator AND Python3_Interpreter_FOUND)
  add_test(NAME vcan_controller_faults
    COMMAND bash ${PROJECT_SOURCE_DIR}/toolchain/vcan-uml.sh --ifaces "vcan0 vcan1 vcan2 vcan3"
            --timeout 1500 -- bash ${CMAKE_CURRENT_SOURCE_DIR}/run_can_faults.sh
            ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/faults)
  set_tests_properties(vcan_controller_faults PROPERTIES LABELS vcan TIMEOUT 1800)
endif()
