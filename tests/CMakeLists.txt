# Tests. Unit and property tests link GoogleTest; oracle tests also link test-only libraries
# (GLPK, qhull) that the product never depends on.
if(BALANCE_GTEST_FROM_SOURCE)
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
  add_subdirectory(${BALANCE_GTEST_FROM_SOURCE} ${PROJECT_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
  if(NOT TARGET GTest::gtest_main)
    add_library(GTest::gtest_main ALIAS gtest_main)
  endif()
else()
  find_package(GTest REQUIRED)
endif()
include(GoogleTest)
# Precompiled headers for the test programs (scripts/test.sh; off by default).
include(${PROJECT_SOURCE_DIR}/cmake/test_build_speed.cmake)

# Where the shared reference data lives (absent in a user's clone: those tests skip).
get_filename_component(BALANCE_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)

# Programs per test label, for builds that run only some of the tests (scripts/test.sh's
# sanitizer and cross stages): the target `test-programs` builds the programs (and what they run)
# of the tests that `ctest -L "${BALANCE_TEST_LABELS}" -LE "${BALANCE_TEST_EXCLUDE_LABELS}"`
# selects, nothing else; empty BALANCE_TEST_LABELS selects every test. A test's labels are
# matched joined by ":" (see balance_add_test), which for unanchored regular expressions is
# ctest's "any label matches". Every program a test runs must be registered here
# (balance_add_test does it; add_test and direct gtest_discover_tests callers call
# balance_test_programs): scripts/test.sh fails on an unbuilt gtest program it does not know
# (`<target>_NOT_BUILT` in ctest -N) and ctest fails a test whose program is missing.
set(BALANCE_TEST_LABELS "" CACHE STRING "ctest -L regex: test-programs builds only these tests' programs")
set(BALANCE_TEST_EXCLUDE_LABELS "" CACHE STRING "ctest -LE regex, with BALANCE_TEST_LABELS")
add_custom_target(test-programs)
set(BALANCE_TEST_PROGRAMS_SKIPPED ${PROJECT_BINARY_DIR}/test-programs-skipped.txt)
file(WRITE ${BALANCE_TEST_PROGRAMS_SKIPPED} "")
# balance_test_programs(LABELS target...): the tests labelled LABELS (a list or "a:b") run these.
function(balance_test_programs labels)
  list(JOIN labels ":" _labels)
  if(_labels MATCHES "${BALANCE_TEST_LABELS}" AND
     (BALANCE_TEST_EXCLUDE_LABELS STREQUAL "" OR NOT _labels MATCHES "${BALANCE_TEST_EXCLUDE_LABELS}"))
    add_dependencies(test-programs ${ARGN})
  else()
    foreach(_target ${ARGN})
      file(APPEND ${BALANCE_TEST_PROGRAMS_SKIPPED} "${_target}\n")
    endforeach()
  endif()
endfunction()

# balance_add_test(name SOURCES ... [LIBS ...] LABELS ... [COST seconds]): COST, the rough run
# time of one of its test cases on an idle machine, makes ctest -j start the long ones first (it
# has no measured times in a fresh build directory).
function(balance_add_test name)
  cmake_parse_arguments(T "" "COST" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE balance GTest::gtest_main ${T_LIBS})
  tool_target_options(${name})
  balance_test_build_speed(${name})
  # EIGEN_NO_AUTOMATIC_RESIZING: as the real-time libraries (toolchain/flags.cmake), which no
  # longer pass it on to their consumers.
  target_compile_definitions(${name} PRIVATE EIGEN_NO_AUTOMATIC_RESIZING
    BALANCE_SHARED_DIR="${BALANCE_SHARED_DIR}"
    BALANCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # One label joining all of them ("unit:oracle"): CMake 3.25's gtest_discover_tests cannot
  # pass a list-valued property, and ctest -L / -LE take regular expressions, so
  # `ctest -L oracle` and `-LE slow` still select by any part.
  list(JOIN T_LABELS ":" _labels)
  set(_cost)
  if(T_COST)
    set(_cost COST ${T_COST})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS "${_labels}" ${_cost})
  balance_test_programs("${_labels}" ${name})
endfunction()

add_subdirectory(support)
add_subdirectory(unit)
add_subdirectory(wbc)
add_subdirectory(hal)
add_subdirectory(fuzz)  # libFuzzer targets (clang), after hal/ (its protocol sources)
if(TARGET sim_physics)
  add_subdirectory(sim)
endif()
add_subdirectory(firmware)
if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(vcan)
endif()
if(BALANCE_BUILD_TOOLS)
  add_subdirectory(cli)
endif()
if(BALANCE_BUILD_BENCH AND NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(bench)
endif()
if(BALANCE_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(NOT CMAKE_CROSSCOMPILING AND NOT BALANCE_SANITIZE)
  add_subdirectory(timing)  # instruction budgets under callgrind (label timing)
endif()
# Source-size lint (label lint, < 1 s): no non-test source file in balance/ wbc/ hal/ sim/
# firmware/ models/ python/ over 600 lines, no function over 120 (issue 14; a brace-counting
# heuristic, scripts/check-source-size.py).
if(NOT CMAKE_CROSSCOMPILING)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  add_test(NAME lint_source_size
    COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check-source-size.py
            ${PROJECT_SOURCE_DIR})
  set_tests_properties(lint_source_size PROPERTIES LABELS lint)
endif()
