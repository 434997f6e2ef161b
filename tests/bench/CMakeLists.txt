# Google Benchmark programs (Debian libbenchmark-dev). Numbers go into the README.
find_package(benchmark REQUIRED)
add_executable(bench_balance_region bench_balance_region.cpp)
target_link_libraries(bench_balance_region PRIVATE balance hal benchmark::benchmark)  # hal: perf_counters.hpp
tool_target_options(bench_balance_region)
# The support-LP benchmark reaches into the library's internal formulation.
target_include_directories(bench_balance_region PRIVATE ${PROJECT_SOURCE_DIR}/balance/src)

# The whole-body controller step and its QP on the scripted HRP-4 scenes.
if(TARGET hrp4_description)
  add_executable(wbc_bench wbc_bench.cpp)
  target_link_libraries(wbc_bench PRIVATE wbc hal hrp4_description wbc_loaders benchmark::benchmark)
  target_include_directories(wbc_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/wbc/controller)
  tool_target_options(wbc_bench)
endif()

# The paper's evaluation (Table I, the linearization figure) from the contact sets of our own
# scenario 2 run (data/push_box_contact_sets.bin, written by record_contact_sets; see README).
if(TARGET firmware_backend)
  # Run by hand to regenerate the data file (it runs the whole push-box simulation).
  add_executable(record_contact_sets EXCLUDE_FROM_ALL record_contact_sets.cpp)
  target_link_libraries(record_contact_sets PRIVATE firmware_backend firmware_scenario_file)
  tool_target_options(record_contact_sets)
endif()

add_executable(paper_table1 paper_table1.cpp)
target_link_libraries(paper_table1 PRIVATE balance)
tool_target_options(paper_table1)
# One set per point count: well-formed output, projection volumes against the exact method.
find_program(BALANCE_BENCH_PYTHON NAMES python3 REQUIRED)
add_test(NAME paper_table1_check
  COMMAND ${BALANCE_BENCH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_paper_table1.py
          $<TARGET_FILE:paper_table1> ${CMAKE_CURRENT_SOURCE_DIR}/data/push_box_contact_sets.bin
          ${CMAKE_CURRENT_BINARY_DIR}/paper_table1_check)
set_tests_properties(paper_table1_check PROPERTIES LABELS "bench:paper" TIMEOUT 120)
balance_test_programs("bench:paper" paper_table1)

# The library again with 64 friction sides (capacity.hpp, BALANCE_MAX_FRICTION_SIDES), only for
# the linearization figure's 64-sided reference region; never linked with `balance` itself.
get_target_property(_balance_sources balance SOURCES)
list(TRANSFORM _balance_sources PREPEND ${PROJECT_SOURCE_DIR}/balance/)
add_library(balance_cones64 STATIC EXCLUDE_FROM_ALL ${_balance_sources})
target_include_directories(balance_cones64 PUBLIC ${PROJECT_SOURCE_DIR}/balance/include)
target_compile_definitions(balance_cones64 PUBLIC BALANCE_MAX_FRICTION_SIDES=64)
target_link_libraries(balance_cones64 PUBLIC Eigen3::Eigen Threads::Threads)
rt_target_options(balance_cones64)
add_executable(paper_linearization EXCLUDE_FROM_ALL paper_linearization.cpp)
target_link_libraries(paper_linearization PRIVATE balance_cones64)
tool_target_options(paper_linearization)
