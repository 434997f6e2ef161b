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

# Where the shared reference data lives (absent in a user's clone: those tests skip).
get_filename_component(BALANCE_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)

function(balance_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE balance GTest::gtest_main ${T_LIBS})
  tool_target_options(${name})
  # EIGEN_NO_AUTOMATIC_RESIZING: as the real-time libraries (toolchain/flags.cmake), which no
  # longer pass it on to their consumers.
  target_compile_definitions(${name} PRIVATE EIGEN_NO_AUTOMATIC_RESIZING
    BALANCE_SHARED_DIR="${BALANCE_SHARED_DIR}"
    BALANCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # One label joining all of them ("unit:oracle"): CMake 3.25's gtest_discover_tests cannot
  # pass a list-valued property, and ctest -L / -LE take regular expressions, so
  # `ctest -L oracle` and `-LE slow` still select by any part.
  list(JOIN T_LABELS ":" _labels)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS "${_labels}")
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
