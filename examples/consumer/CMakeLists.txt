# An outside project using the installed hrp4_balance package:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.22)
project(hrp4_balance_consumer LANGUAGES CXX)

find_package(hrp4_balance 0.1 CONFIG REQUIRED)

add_executable(two_feet_region two_feet_region.cpp)
target_link_libraries(two_feet_region PRIVATE hrp4_balance::balance)

# The robot model from the installed data, through the other exported targets.
add_executable(robot_model robot_model.cpp)
target_link_libraries(robot_model PRIVATE hrp4_balance::wbc_loaders hrp4_balance::sim
                                          hrp4_balance::hal_can_master)
