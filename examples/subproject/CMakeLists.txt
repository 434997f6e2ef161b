# A parent project that builds hrp4_balance from source with add_subdirectory() (no install):
#   cmake -S examples/subproject -B build-sub -DHRP4_BALANCE_SOURCE_DIR=<this repository>
# The same target names as the installed package (hrp4_balance::balance, ...); the project's
# tests stay off (BALANCE_BUILD_TESTS defaults to OFF when it is not the top-level project).
cmake_minimum_required(VERSION 3.22)
project(hrp4_balance_subproject LANGUAGES CXX)

set(HRP4_BALANCE_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../.. CACHE PATH "hrp4_balance sources")
add_subdirectory(${HRP4_BALANCE_SOURCE_DIR} hrp4_balance EXCLUDE_FROM_ALL)

add_executable(two_feet_region ../consumer/two_feet_region.cpp)
target_link_libraries(two_feet_region PRIVATE hrp4_balance::balance)
