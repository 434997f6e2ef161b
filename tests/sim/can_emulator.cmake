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
