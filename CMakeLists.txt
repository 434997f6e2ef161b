cmake_minimum_required(VERSION 3.22)
project(hrp4_balance VERSION 0.1.0
  DESCRIPTION "Multi-contact CoM balance regions and a real-time balance controller for HRP-4"
  LANGUAGES CXX)

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)
include(CMakeDependentOption)
include(${PROJECT_SOURCE_DIR}/toolchain/flags.cmake)

# Tests: the standard BUILD_TESTING switch (include(CTest)), and BALANCE_BUILD_TESTS, ON when
# this is the top-level project (OFF under a parent's add_subdirectory). Both must be ON. The
# test-only dependencies (GoogleTest, GLPK, qhull, MuJoCo, urdfdom, Google Benchmark) are
# looked for in tests/ only.
if(PROJECT_IS_TOP_LEVEL)
  include(CTest)
endif()
option(BALANCE_BUILD_TESTS "Build this project's tests (also needs BUILD_TESTING)"
       ${PROJECT_IS_TOP_LEVEL})
option(BALANCE_BUILD_TOOLS "Build the command-line tools (need nlohmann-json and tinyxml2)" ON)
option(BALANCE_ORACLE_TESTS "Build tests that use test-only oracles (GLPK, qhull)" ON)
option(BALANCE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(WBC_BUILD_LOADERS "Build the URDF / RSDF loaders (need tinyxml2)" ON)
option(SIM_BUILD_PHYSICS "Build the ODE physics of the simulator (needs libode-dev)" ON)
option(BALANCE_NO_MALLOC_CHECK "Build the allocation-checking test variant" ON)
# The Python module (pybind11) wraps the contact-set reader of the tools.
cmake_dependent_option(BALANCE_BUILD_PYTHON
  "Build the hrp4_balance Python module (needs pybind11-dev, python3-numpy)" ON
  "BALANCE_BUILD_TOOLS;NOT CMAKE_CROSSCOMPILING;NOT BALANCE_SANITIZE" OFF)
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
add_subdirectory(models)
if(SIM_BUILD_PHYSICS AND NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(sim)
endif()
add_subdirectory(firmware)
if(BALANCE_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# Installed package (find_package(hrp4_balance), pkg-config) and the data under
# share/hrp4_balance/, mirrored into the build tree.
include(${PROJECT_SOURCE_DIR}/cmake/install.cmake)

if(BUILD_TESTING AND BALANCE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
