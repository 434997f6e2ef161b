# Deterministic timing tests (CTest label `timing`, tests/timing/README.md): each test runs one
# cyclic function on fixed recorded inputs under valgrind's callgrind, counts its instructions
# exactly and checks them against budgets.json (fails above a budget or more than 10 % under
# it). Host Release builds only: counts of another compiler, flags or processor are not
# comparable (the runner then checks determinism only and skips), and callgrind cannot run a
# sanitizer build.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
# The system interpreter when there is one: a pyenv shim costs a second per test.
find_program(TIMING_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT TIMING_PYTHON)
  set(TIMING_PYTHON ${Python3_EXECUTABLE})
endif()
find_program(TIMING_VALGRIND valgrind)
find_path(TIMING_CALLGRIND_INCLUDE valgrind/callgrind.h)
if(NOT TIMING_CALLGRIND_INCLUDE)
  message(STATUS "valgrind/callgrind.h not found (Debian valgrind): no timing tests")
  return()
endif()
if(NOT TIMING_VALGRIND)
  set(TIMING_VALGRIND "")  # the tests then skip and say why
endif()

# Test-only slowdown: -DTIMING_INJECT_SLOWDOWN=<function> runs that function twice inside its
# measured region (callgrind_count.hpp), so its budget test must fail.
set(TIMING_INJECT_SLOWDOWN "" CACHE STRING "Timing tests: function whose measured call runs twice")
string(TOUPPER "${CMAKE_BUILD_TYPE}" _timing_config)
string(STRIP "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_timing_config}}" _timing_flags)
set(TIMING_TOOLCHAIN "${CMAKE_CXX_COMPILER_ID}-${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_BUILD_TYPE} \
${CMAKE_SYSTEM_PROCESSOR} ${_timing_flags}")

function(timing_program name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS})
  target_include_directories(${name} PRIVATE ${TIMING_CALLGRIND_INCLUDE})
  target_compile_definitions(${name} PRIVATE TIMING_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  if(TIMING_INJECT_SLOWDOWN)
    target_compile_definitions(${name} PRIVATE TIMING_INJECT_SLOWDOWN="${TIMING_INJECT_SLOWDOWN}")
  endif()
  tool_target_options(${name})
endfunction()

# timing_case(<test name> <program> [REPEAT n] <args>...): one CTest test `timing.<name>`.
function(timing_case name program)
  cmake_parse_arguments(T "" "REPEAT" "" ${ARGN})
  if(NOT T_REPEAT)
    set(T_REPEAT 1)
  endif()
  add_test(NAME timing.${name}
           COMMAND ${TIMING_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_timing.py
                   --valgrind=${TIMING_VALGRIND} --program=$<TARGET_FILE:${program}>
                   --budgets=${CMAKE_CURRENT_SOURCE_DIR}/budgets.json
                   "--toolchain=${TIMING_TOOLCHAIN}" --repeat=${T_REPEAT} --name=${name}
                   -- ${T_UNPARSED_ARGUMENTS})
  set_tests_properties(timing.${name} PROPERTIES LABELS timing SKIP_RETURN_CODE 77 TIMEOUT 240)
endfunction()

timing_program(timing_balance SOURCES timing_balance.cpp LIBS balance)
foreach(points 8 13 17)
  timing_case(region_exact_${points} timing_balance REPEAT 2 region_exact_${points})
  timing_case(region_static_${points} timing_balance region_static_${points})
endforeach()
timing_case(region_projection_17 timing_balance region_projection_17)
timing_case(region_exact_worst timing_balance region_exact_worst)
# REPEAT 2: two runs whose counts must be identical, sample for sample.
timing_case(lp_warm_resolve timing_balance REPEAT 2 lp_warm_resolve)
timing_case(lp_cold_solve timing_balance lp_cold_solve)

# The whole-body update() over the recorded push-box run (data/push_box_update.rec).
if(TARGET hrp4_description)
  timing_program(timing_wbc SOURCES timing_wbc.cpp LIBS wbc hrp4_description)
  timing_case(wbc_update timing_wbc REPEAT 2 wbc_update 200)
  timing_case(wbc_update_cold timing_wbc wbc_update_cold 200)
  # Every counted tick's QP from the equality-only working set with the per-tick budget: the
  # capped tick (REPEAT 2: identical counts run to run).
  timing_case(wbc_update_capped timing_wbc REPEAT 2 wbc_update_capped 200)
endif()
# The recorder (run by hand, see README.md): the firmware loop on the simulation. Not built by
# default (`ninja record_push_box`): it uses the loop's accessors, which a firmware refactoring
# may rename, and only a new recording needs it.
if(TARGET firmware_backend)
  add_executable(record_push_box EXCLUDE_FROM_ALL record_push_box.cpp)
  target_link_libraries(record_push_box PRIVATE firmware_backend firmware_scenario_file)
  tool_target_options(record_push_box)
  # The HAL stream of the push-box run (data/push_box_hal.rec) for control_tick, run by hand.
  add_executable(record_control_tick EXCLUDE_FROM_ALL record_control_tick.cpp)
  target_link_libraries(record_control_tick PRIVATE firmware_backend firmware_scenario_file)
  tool_target_options(record_control_tick)
endif()
# One whole control tick (firmware::ControlStep::run) over the recorded HAL stream, replayed by
# ReplayHal (no physics): links the step's library only, no backend.
if(TARGET firmware_app)
  timing_program(timing_control_tick SOURCES timing_control_tick.cpp LIBS firmware_app
    firmware_scenario_file)
  timing_case(control_tick timing_control_tick REPEAT 2 control_tick 200)
endif()

# The CAN master's protocol work of one cycle and its frame decoders (hal/can, no socket).
timing_program(timing_can SOURCES timing_can.cpp LIBS hal_can_master)
timing_case(can_cycle timing_can REPEAT 2 can_cycle)
timing_case(can_decoders timing_can can_decoders)
timing_case(can_read_worst timing_can can_read_worst)

# One ODE substep of the simulator.
if(TARGET sim_physics AND TARGET sim_robot_fixture)  # the robot from the URDF reader
  timing_program(timing_sim SOURCES timing_sim.cpp LIBS sim_physics sim_robot_fixture)
  target_compile_definitions(timing_sim PRIVATE TIMING_HRP4_URDF="${PROJECT_SOURCE_DIR}/models/hrp4/hrp4.urdf")
  timing_case(sim_substep timing_sim REPEAT 2 sim_substep)
endif()

# The hardware-counter helper of the benchmarks (hal/perf_counters.hpp).
balance_add_test(test_perf_counters SOURCES test_perf_counters.cpp LIBS hal LABELS unit)
