# Tests of sim/ (the ODE physics and the HAL backend over it). The HRP-4 half-sitting comes
# from models/ (test-only use: sim/ itself depends on no code of ours but hal/).
function(sim_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  balance_add_test(${name} SOURCES ${T_SOURCES} LIBS sim_physics sim_robot_fixture ${T_LIBS}
                   LABELS ${T_LABELS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/models/include
                                             ${PROJECT_SOURCE_DIR}/wbc/include)
  target_compile_definitions(${name} PRIVATE
    SIM_HRP4_URDF="${PROJECT_SOURCE_DIR}/models/hrp4/hrp4.urdf")
endfunction()

if(TARGET wbc_loaders)  # the controller's URDF loader is the mass / kinematics oracle
  sim_add_test(sim_physics_test SOURCES physics_world_test.cpp LIBS alloc_counter wbc_loaders
               LABELS unit)
endif()

if(TARGET sim_hal AND TARGET wbc_loaders)  # the HAL backend; the URDF loader gives the oracles
  sim_add_test(sim_hal_test SOURCES sim_robot_hal_test.cpp LIBS sim_hal alloc_counter wbc_loaders
               LABELS unit)
endif()

if(BALANCE_BUILD_BENCH AND NOT CMAKE_CROSSCOMPILING AND TARGET sim_robot_fixture)
  find_package(benchmark REQUIRED)
  add_executable(sim_physics_bench physics_world_bench.cpp)
  target_link_libraries(sim_physics_bench PRIVATE sim_physics sim_robot_fixture benchmark::benchmark)
  target_compile_definitions(sim_physics_bench PRIVATE
    SIM_HRP4_URDF="${PROJECT_SOURCE_DIR}/models/hrp4/hrp4.urdf")
  tool_target_options(sim_physics_bench)
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/can_emulator.cmake)
