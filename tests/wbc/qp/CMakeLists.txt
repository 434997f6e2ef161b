# QP solver: KKT property tests, brute-force active-set oracle, degenerate / warm-start /
# error-status / no-allocation / determinism tests; GLPK feasibility oracle for kInfeasible.
# The random-QP generators, compiled once for the tests and the benchmark (each compiled them
# again: 2 x 10 s of CPU in the host build, 17 s in the sanitizer stage). wbc: the same EIGEN_*
# definitions as the programs that link it.
add_library(wbc_qp_test_util STATIC qp_test_util.cpp)
target_link_libraries(wbc_qp_test_util PUBLIC wbc)
target_compile_definitions(wbc_qp_test_util PUBLIC EIGEN_NO_AUTOMATIC_RESIZING)
tool_target_options(wbc_qp_test_util)
wbc_add_test(test_qp_solver SOURCES test_qp_solver.cpp LIBS wbc_qp_test_util alloc_counter
             LABELS unit)
if(BALANCE_ORACLE_TESTS)
  if(NOT GLPK_LIB)
    find_library(GLPK_LIB glpk REQUIRED)
  endif()
  wbc_add_test(test_qp_solver_glpk SOURCES test_qp_solver_glpk.cpp
               LIBS wbc_qp_test_util ${GLPK_LIB} LABELS unit oracle)
endif()

# Timing at the whole-body controller's QP size (not a test).
if(BALANCE_BUILD_BENCH AND NOT CMAKE_CROSSCOMPILING)
  find_package(benchmark REQUIRED)
  add_executable(bench_qp_solver bench_qp_solver.cpp)
  target_link_libraries(bench_qp_solver PRIVATE wbc_qp_test_util benchmark::benchmark)
  tool_target_options(bench_qp_solver)
endif()
