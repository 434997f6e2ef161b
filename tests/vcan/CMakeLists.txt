# Tests on real Linux SocketCAN (vcan). They run through toolchain/vcan-vm.sh: directly when the
# host kernel has vcan, else inside a qemu VM booted from Debian's kernel (label `vcan`; the
# first run downloads the kernel once into $VCAN_VM_WORK, default ~/.cache/hrp4-vcan-vm).
# One add_test per binary: gtest discovery would run the binary on the host, which cannot.
set(BALANCE_VCAN_VM ${PROJECT_SOURCE_DIR}/toolchain/vcan-vm.sh)

# tc (iproute2) and sch_tbf let the bus-layer test build a slow transmit queue (EAGAIN /
# ENOBUFS); without tc that test case skips.
find_program(BALANCE_TC_EXECUTABLE tc PATHS /usr/sbin /sbin)
set(_vcan_tc_args)
if(BALANCE_TC_EXECUTABLE)
  set(_vcan_tc_args --file ${BALANCE_TC_EXECUTABLE} --module sch_tbf)
endif()

add_executable(test_socketcan_vcan test_socketcan_vcan.cpp)
target_link_libraries(test_socketcan_vcan PRIVATE hal_socketcan alloc_counter GTest::gtest_main)
tool_target_options(test_socketcan_vcan)
add_test(NAME vcan_socketcan
  COMMAND bash ${BALANCE_VCAN_VM} --ifaces "vcan0 vcan1 vcan2 vcan3" --timeout 240 ${_vcan_tc_args}
          -- $<TARGET_FILE:test_socketcan_vcan> --gtest_color=no)
set_tests_properties(vcan_socketcan PROPERTIES LABELS vcan TIMEOUT 300 COST 120)
balance_test_programs(vcan test_socketcan_vcan)
include(${CMAKE_CURRENT_SOURCE_DIR}/can_master.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/can_scenario.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/can_faults.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/bus_timing.cmake)
