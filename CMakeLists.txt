cmake_minimum_required(VERSION 3.22)
project(hrp4_balance LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(toolchain/flags.cmake)

option(BALANCE_BUILD_TOOLS "Build the command-line tools (need nlohmann-json and tinyxml2)" ON)
option(BALANCE_BUILD_TESTS "Build the tests" ON)
option(BALANCE_ORACLE_TESTS "Build tests that use test-only oracles (GLPK, qhull)" ON)
option(BALANCE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(WBC_BUILD_LOADERS "Build the URDF / RSDF loaders (need tinyxml2)" ON)
option(SIM_BUILD_PHYSICS "Build the ODE physics of the simulator (needs libode-dev)" ON)
option(BALANCE_NO_MALLOC_CHECK "Build the allocation-checking test variant" ON)
set(BALANCE_SANITIZE "" CACHE STRING "Sanitizers for a test build, e.g. address,undefined")

if(BALANCE_SANITIZE)
  add_compile_options(-fsanitize=${BALANCE_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  if(BALANCE_SANITIZE MATCHES "undefined")
    # UBSan's vptr check needs RTTI, which the real-time libraries are built without: a test
    # (with RTTI) calling a polymorphic real-time class (the HAL backends) would not link.
    add_compile_options(-fno-sanitize=vptr)
  endif()
  add_link_options(-fsanitize=${BALANCE_SANITIZE})
endif()

# Eigen (header-only). A cross build points EIGEN3_INCLUDE_DIR at the host headers.
if(EIGEN3_INCLUDE_DIR)
  add_library(Eigen3::Eigen INTERFACE IMPORTED)
  set_target_properties(Eigen3::Eigen PROPERTIES INTERFACE_INCLUDE_DIRECTORIES ${EIGEN3_INCLUDE_DIR})
else()
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
endif()

find_package(Threads REQUIRED)

add_subdirectory(balance)
add_subdirectory(hal)
add_subdirectory(wbc)
if(WBC_BUILD_LOADERS)
  add_subdirectory(models)
endif()
if(SIM_BUILD_PHYSICS AND NOT CMAKE_CROSSCOMPILING AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim/CMakeLists.txt)
  add_subdirectory(sim)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/firmware/CMakeLists.txt)
  add_subdirectory(firmware)
endif()

if(BALANCE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
