# The CAN master (hal_can_master) on real SocketCAN vcan buses against a scripted node set (a
# thread of the test playing every node of the layout). One add_test: the binary runs inside
# User-Mode Linux (toolchain/vcan-uml.sh) when the host kernel has no vcan.
add_executable(test_can_master_vcan test_can_master_vcan.cpp)
target_include_directories(test_can_master_vcan PRIVATE ${PROJECT_SOURCE_DIR}/tests/hal)
target_link_libraries(test_can_master_vcan PRIVATE hal_can_master alloc_counter GTest::gtest_main)
tool_target_options(test_can_master_vcan)
add_test(NAME vcan_can_master
  COMMAND bash ${PROJECT_SOURCE_DIR}/toolchain/vcan-uml.sh --ifaces "vcan0 vcan1 vcan2 vcan3"
          --timeout 400 -- $<TARGET_FILE:test_can_master_vcan> --gtest_color=no)
set_tests_properties(vcan_can_master PROPERTIES LABELS vcan TIMEOUT 450 COST 120)
balance_test_programs(vcan test_can_master_vcan)
