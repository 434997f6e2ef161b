# Rigid-body algorithms (wbc/src/dynamics.cpp): finite-difference / energy / momentum oracles
# on random tree models and on the URDF models (those need the loader).
set(_dyn_libs)
if(TARGET wbc_loaders)
  set(_dyn_libs wbc_loaders)
endif()
wbc_add_test(test_wbc_dynamics SOURCES dynamics_test.cpp LIBS ${_dyn_libs} LABELS unit)
# No heap allocation in a full control-cycle update.
wbc_add_test(test_wbc_dynamics_alloc SOURCES dynamics_alloc_test.cpp LIBS alloc_counter ${_dyn_libs}
             LABELS unit)
if(TARGET wbc_loaders)  # the URDF cases (HRP-4, HRP-4C, JVRC-1); random models always
  target_compile_definitions(test_wbc_dynamics PRIVATE WBC_HAVE_LOADERS)
  target_compile_definitions(test_wbc_dynamics_alloc PRIVATE WBC_HAVE_LOADERS)
endif()

if(BALANCE_BUILD_BENCH AND NOT CMAKE_CROSSCOMPILING)
  find_package(benchmark REQUIRED)
  add_executable(bench_wbc_dynamics bench_dynamics.cpp)
  target_link_libraries(bench_wbc_dynamics PRIVATE wbc ${_dyn_libs} benchmark::benchmark)
  tool_target_options(bench_wbc_dynamics)
  target_compile_definitions(bench_wbc_dynamics PRIVATE
    WBC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models" BALANCE_SHARED_DIR="${BALANCE_SHARED_DIR}")
endif()
