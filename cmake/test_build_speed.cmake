# Build-time savings for the test stages (scripts/test.sh turns them on; off by default, so a
# developer's ccache build is unchanged: ccache does not cache a compilation that uses a
# precompiled header unless told to be sloppy about it).
#
# BALANCE_TEST_PCH: the test programs of balance_add_test compile with a precompiled header
# (GoogleTest, Eigen's Core and Geometry, the standard headers the tests use most), built once
# and reused by every test (REUSE_FROM): parsing those headers was a fifth of a test source's
# compile time (ASan stage: 76 -> 62 s of CPU for 7 test sources; the two headers 17 s). The header only adds includes: a test compiles the same code with it
# or without it. GCC uses a precompiled header only where the macros it tests are defined the
# same way, and wbc makes EIGEN_STACK_ALLOCATION_LIMIT public (it also decides which of Eigen's
# temporaries go on the stack): so there are two, balance_test_pch for the tests that do not
# link wbc and balance_test_pch_wbc for those that do, each with its tests' definitions. A test
# whose flags differ gets the warning -Winvalid-pch (not an error) and parses its headers as
# before; a test whose sources #define or #undef a macro has no precompiled header.
option(BALANCE_TEST_PCH "Test programs share one precompiled header (GoogleTest, Eigen, std)" OFF)

set(BALANCE_TEST_PCH_HEADERS
  <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry>
  <algorithm> <array> <chrono> <cmath> <cstdint> <cstdio> <cstdlib> <cstring> <filesystem>
  <fstream> <functional> <limits> <map> <memory> <random> <set> <sstream> <string> <vector>)

if(BALANCE_TEST_PCH)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/balance_test_pch.cpp "// the precompiled headers' host\n")
  foreach(_pch balance_test_pch balance_test_pch_wbc)
    add_library(${_pch} OBJECT ${CMAKE_CURRENT_BINARY_DIR}/balance_test_pch.cpp)
    target_link_libraries(${_pch} PRIVATE Eigen3::Eigen GTest::gtest)
    tool_target_options(${_pch})
    target_compile_definitions(${_pch} PRIVATE EIGEN_NO_AUTOMATIC_RESIZING)
    target_precompile_headers(${_pch} PRIVATE ${BALANCE_TEST_PCH_HEADERS})
  endforeach()
  target_link_libraries(balance_test_pch_wbc PRIVATE wbc)
endif()

# Whether `target` gets wbc's public compile definitions: wbc among its own libraries or in the
# usage requirements (INTERFACE_LINK_LIBRARIES, $<LINK_ONLY:> excluded) of those.
function(_balance_test_links_wbc target out)
  get_target_property(_todo ${target} LINK_LIBRARIES)
  set(_seen)
  while(_todo)
    list(POP_FRONT _todo _t)
    if(NOT TARGET ${_t} OR _t IN_LIST _seen)
      continue()
    endif()
    list(APPEND _seen ${_t})
    get_target_property(_alias ${_t} ALIASED_TARGET)
    if(_alias)
      set(_t ${_alias})
    endif()
    if(_t STREQUAL "wbc")
      set(${out} TRUE PARENT_SCOPE)
      return()
    endif()
    get_target_property(_libs ${_t} INTERFACE_LINK_LIBRARIES)
    if(_libs)
      list(APPEND _todo ${_libs})
    endif()
  endwhile()
  set(${out} FALSE PARENT_SCOPE)
endfunction()

function(_balance_test_use_pch target)
  # A target can opt out (BALANCE_TEST_NO_PCH: a false warning that only the precompiled
  # header's different inlining brings up, see tests/wbc/model).
  get_target_property(_no_pch ${target} BALANCE_TEST_NO_PCH)
  if(_no_pch)
    return()
  endif()
  # A source that defines a macro itself (before its includes: EIGEN_RUNTIME_NO_MALLOC, say)
  # must see its headers after that definition, not before it in the precompiled header.
  get_target_property(_sources ${target} SOURCES)
  get_target_property(_dir ${target} SOURCE_DIR)
  foreach(_src ${_sources})
    if(NOT IS_ABSOLUTE ${_src})
      set(_src ${_dir}/${_src})
    endif()
    if(EXISTS ${_src})
      file(STRINGS ${_src} _defines REGEX "^[ \t]*#[ \t]*(define|undef)[ \t]")
      if(_defines)
        return()
      endif()
    endif()
  endforeach()
  _balance_test_links_wbc(${target} _wbc)
  if(_wbc)
    target_precompile_headers(${target} REUSE_FROM balance_test_pch_wbc)
  else()
    target_precompile_headers(${target} REUSE_FROM balance_test_pch)
  endif()
  target_compile_options(${target} PRIVATE -Wno-error=invalid-pch)
endfunction()

# balance_test_build_speed(target): applies the options above to one test program (once the
# tests/ directory is read, when the program's libraries are all known).
function(balance_test_build_speed target)
  if(BALANCE_TEST_PCH)
    # EVAL: a deferred call's arguments are evaluated when it runs; the name is fixed now.
    cmake_language(EVAL CODE "cmake_language(DEFER DIRECTORY [[${PROJECT_SOURCE_DIR}/tests]]
                                             CALL _balance_test_use_pch [[${target}]])")
  endif()
endfunction()

# BALANCE_UNITY_BUILD: the multi-source libraries below compile as CMake unity sources (their
# .cpp files #included into translation units of up to 8), so the headers they share (Eigen above
# all) are parsed, instantiated and, under the sanitizers, instrumented once per unit instead of
# once per file (ASan + UBSan at -O1, 8 of balance's sources: 27.8 -> 11.8 s of CPU). Only for
# the sanitizer stage (scripts/test.sh): it changes which code the optimiser sees together, so
# the -O3 builds, whose instruction counts tests/timing/budgets.json holds, stay one object per
# source. Not in the list: hal_can_protocol, hal_can_master and sim_physics, whose sources
# define helpers of the same name in their anonymous namespaces (a unit would see both).
option(BALANCE_UNITY_BUILD "Compile the multi-source libraries as unity sources" OFF)
set(BALANCE_UNITY_TARGETS balance balance_io wbc wbc_loaders hal hal_socketcan hrp4_description
    sim_hal sim_can_emulator firmware_app firmware_cli hrp4_joint_emulator_cli)
if(BALANCE_UNITY_BUILD)
  foreach(_target ${BALANCE_UNITY_TARGETS})
    if(TARGET ${_target})
      set_target_properties(${_target} PROPERTIES UNITY_BUILD ON)
    endif()
  endforeach()
endif()
