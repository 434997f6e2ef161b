# Test-support libraries (never linked into the product).

# alloc_counter: counting replacements of operator new/delete and of glibc's malloc family,
# for "no heap allocation in the control step" tests. See alloc_counter.hpp.
add_library(alloc_counter STATIC alloc_counter.cpp)
target_include_directories(alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
tool_target_options(alloc_counter)
if(BALANCE_SANITIZE)
  # The sanitizer runtime owns malloc: only operator new/delete are counted then.
  target_compile_definitions(alloc_counter PUBLIC BALANCE_ALLOC_COUNTER_NO_MALLOC)
endif()

# sim_robot_fixture: the simulator's robot read from a URDF as the programs do
# (sim_robot_fixture.hpp, firmware/sim_robot_description.hpp).
if(TARGET firmware_sim_robot)
  add_library(sim_robot_fixture INTERFACE)
  target_include_directories(sim_robot_fixture INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(sim_robot_fixture INTERFACE firmware_sim_robot)
endif()
