# Bus timing from a capture (issue 5): candump (Debian's can-utils) records a real-time run of the
# CAN master (hal::can::CanRobotHal, CycleMode::kRealTime) against hrp4-joint-emulator --plant
# kinematic (the bus-timing bench: no physics, so qemu's slow floating point does not matter)
# inside the qemu VM (toolchain/vcan-vm.sh; UML's ~80 us system calls cannot hold 5 ms), and
# tests/vcan/check_candump.py checks the capture on the host: SYNC period 5 ms (mean within 1 %),
# every node's PDOs each cycle, bus load against the budget; latencies and jitter are reported.
# Included from tests/vcan/CMakeLists.txt.
find_program(BALANCE_PYTHON3 python3)
if(BALANCE_PYTHON3)
  # The checker's own test: parser, ISO 11898-1 bit lengths and the completeness check on a
  # hand-written log (no VM, no vcan).
  add_test(NAME candump_checker
    COMMAND ${BALANCE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_candump.py --self-test
            ${CMAKE_CURRENT_SOURCE_DIR}/data/candump_sample.log)
  set_tests_properties(candump_checker PROPERTIES LABELS unit TIMEOUT 60)
endif()

# The emulator's bench plant (--plant kinematic) without sockets: lag, sensors, configuration.
if(TARGET sim_can_emulator)
  balance_add_test(sim_can_emulator_kinematic_test
    SOURCES test_can_emulator_kinematic.cpp
    LIBS sim_can_emulator LABELS unit)
endif()

if(TARGET hrp4-joint-emulator AND TARGET hal_can_master AND NOT CMAKE_CROSSCOMPILING)
  add_executable(test_can_bus_timing test_can_bus_timing.cpp)
  target_link_libraries(test_can_bus_timing PRIVATE hal_can_master wbc_loaders)
  target_compile_definitions(test_can_bus_timing PRIVATE
    HRP4_JOINT_EMULATOR="$<TARGET_FILE:hrp4-joint-emulator>"
    HRP4_URDF="${PROJECT_SOURCE_DIR}/models/hrp4/hrp4.urdf")
  tool_target_options(test_can_bus_timing)
  add_dependencies(test_can_bus_timing hrp4-joint-emulator)
  find_program(BALANCE_CANDUMP candump)
  # Real time needs a host that can hold 5 ms inside the VM: a KVM host or a kernel with vcan.
  # Measured here (no KVM, qemu TCG, 2 shared cores): SYNC period mean 5.9-6.7 ms over 2000
  # cycles, 475-928 timer overruns, feedback lost (an idle VM's 5 ms clock_nanosleep loop alone
  # wakes > 1 ms late 182 times in 2000); UML cannot either (~80 us per system call). So this
  # test is opt-in (-DBALANCE_VCAN_REALTIME_TESTS=ON, label vcan:realtime); the lock-step capture
  # of vcan_scenario_push_box checks per-cycle completeness and the bus load on every machine.
  option(BALANCE_VCAN_REALTIME_TESTS "Run the 5 ms real-time bus test (needs KVM or native vcan)" OFF)
  if(BALANCE_PYTHON3 AND BALANCE_CANDUMP AND BALANCE_VCAN_REALTIME_TESTS)
    add_test(NAME vcan_bus_timing
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bus_timing.sh
              ${CMAKE_CURRENT_BINARY_DIR}/bus_timing $<TARGET_FILE:test_can_bus_timing>
              $<TARGET_FILE:hrp4-joint-emulator> ${PROJECT_SOURCE_DIR}/models/hrp4/hrp4.urdf
              ${BALANCE_CANDUMP})
    set_tests_properties(vcan_bus_timing PROPERTIES LABELS "vcan:realtime" TIMEOUT 300)
    balance_test_programs(vcan:realtime test_can_bus_timing hrp4-joint-emulator)
  endif()
endif()
