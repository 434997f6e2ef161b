# QP solver: KKT property tests, brute-force active-set oracle, degenerate / warm-start /
# error-status / no-allocation / determinism tests; GLPK feasibility oracle for kInfeasible.
wbc_add_test(test_qp_solver SOURCES test_qp_solver.cpp qp_test_util.cpp LIBS alloc_counter
             LABELS unit)
if(BALANCE_ORACLE_TESTS)
  if(NOT GLPK_LIB)
    find_library(GLPK_LIB glpk REQUIRED)
  endif()
  wbc_add_test(test_qp_solver_glpk SOURCES test_qp_solver_glpk.cpp qp_test_util.cpp
               LIBS ${GLPK_LIB} LABELS unit oracle)
endif()

# Timing at the whole-body controller's QP size (not a test).
if(BALANCE_BUILD_BENCH AND NOT CMAKE_CROSSCOMPILING)
  find_package(benchmark REQUIRED)
  add_executable(bench_qp_solver bench_qp_solver.cpp qp_test_util.cpp)
  target_link_libraries(bench_qp_solver PRIVATE wbc benchmark::benchmark)
  tool_target_options(bench_qp_solver)
endif()
