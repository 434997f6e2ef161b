# sim_physics: the ODE physics of the simulation (the robot from a plain description struct,
# floor, table, box, position servos, sensors). Depends on external libraries only (ODE, Eigen):
# it reads no file; sim_hal (below) adapts it to the HAL.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(ODE QUIET IMPORTED_TARGET ode)
endif()
if(NOT TARGET PkgConfig::ODE)
  message(FATAL_ERROR "ODE (libode-dev) not found: install it, or configure with "
                      "-DSIM_BUILD_PHYSICS=OFF for a build without the simulation")
endif()
add_library(sim_physics
  src/physics_world.cpp
  src/physics_world_build.cpp
  src/physics_world_sensors.cpp
  src/status.cpp
)
target_include_directories(sim_physics PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sim_physics PUBLIC Eigen3::Eigen PRIVATE PkgConfig::ODE)
# Debian's libode is the double-precision build; the headers default to dDOUBLE, say it anyway.
target_compile_definitions(sim_physics PRIVATE dIDEDOUBLE)
rt_target_options(sim_physics)

# sim_hal: the simulation backend of the HAL (sim::SimRobotHal, hal::RobotHal over a
# PhysicsWorld). Kept out of sim_physics so that the physics stays HAL-agnostic.
add_library(sim_hal src/sim_robot_hal.cpp)
target_include_directories(sim_hal PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sim_hal PUBLIC hal sim_physics)
rt_target_options(sim_hal)

# The emulated HRP-4 CAN nodes: joint drives, force-torque and IMU nodes on the bus,
# with this physics behind them. In its own file.
include(${CMAKE_CURRENT_SOURCE_DIR}/can_emulator.cmake)
