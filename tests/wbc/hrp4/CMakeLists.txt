# Tests of the bundled HRP-4 description (models/hrp4) and its helper library. liburdfdom is a
# test-only oracle (an independent URDF reader).
find_path(URDFDOM_INCLUDE_DIR urdf_parser/urdf_parser.h PATH_SUFFIXES urdfdom)
find_path(URDFDOM_HEADERS_DIR urdf_model/model.h PATH_SUFFIXES urdfdom_headers)
find_library(URDFDOM_MODEL_LIBRARY urdfdom_model)
if(NOT TARGET hrp4_description OR NOT URDFDOM_INCLUDE_DIR OR NOT URDFDOM_MODEL_LIBRARY
   OR NOT TARGET tinyxml2::tinyxml2)
  message(STATUS "hrp4 tests skipped (need hrp4_description, liburdfdom-dev and tinyxml2)")
  return()
endif()

foreach(t hrp4_urdf_test hrp4_rsdf_test hrp4_load_test robot_config_test)
  wbc_add_test(${t} SOURCES ${t}.cpp
    LIBS hrp4_description wbc_loaders ${URDFDOM_MODEL_LIBRARY} tinyxml2::tinyxml2 LABELS unit)
  target_include_directories(${t} PRIVATE ${URDFDOM_INCLUDE_DIR} ${URDFDOM_HEADERS_DIR}
    ${CMAKE_CURRENT_SOURCE_DIR})
  # GCC 12 reports a false -Wmaybe-uninitialized inside libstdc++'s <regex> at -O2 with
  # sanitizers (std::function in the regex automaton).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${t} PRIVATE -Wno-maybe-uninitialized)
  endif()
endforeach()
# With the precompiled header (BALANCE_TEST_PCH, cmake/test_build_speed.cmake) at -O3 (Release),
# GCC 12 reports a false -Warray-bounds in std::string's copy (urdfdom_chain.hpp's path +
# literal): no precompiled header there.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_BUILD_TYPE STREQUAL "Release")
  set_property(TARGET hrp4_urdf_test PROPERTY BALANCE_TEST_NO_PCH ON)
endif()
