balance_add_test(test_fixed_vector SOURCES test_fixed_vector.cpp LABELS unit)

# LP solver: analytic / constructed / KKT checks (no oracle), GLPK-oracle comparison.
balance_add_test(test_lp_solver SOURCES test_lp_solver.cpp LIBS alloc_counter LABELS unit)
if(BALANCE_ORACLE_TESTS)
  find_library(GLPK_LIB glpk REQUIRED)
  balance_add_test(test_lp_solver_glpk SOURCES test_lp_solver_glpk.cpp LIBS ${GLPK_LIB}
                   LABELS unit oracle)
endif()
# The allocation hook of the no-heap-allocation tests.
balance_add_test(test_alloc_counter SOURCES test_alloc_counter.cpp LIBS alloc_counter LABELS unit)

# Problem validation and construction helpers (balance/src/problem.cpp).
balance_add_test(test_problem SOURCES test_problem.cpp LABELS unit)
# Contact-set I/O (JSON, stabiliplus XML) and the SVG writer (balance/tools).
if(BALANCE_BUILD_TOOLS)
  balance_add_test(test_contact_set_io SOURCES test_contact_set_io.cpp
                   LIBS balance_io tinyxml2::tinyxml2 LABELS unit)
endif()

# Balance regions against an independent GLPK oracle, and oracle-free region properties
# (tests/unit/region_test_stances.hpp: random stances with fixed seeds).
if(BALANCE_ORACLE_TESTS)
  if(NOT GLPK_LIB)
    find_library(GLPK_LIB glpk REQUIRED)
  endif()
  balance_add_test(test_region_oracle SOURCES test_region_oracle.cpp LIBS ${GLPK_LIB}
                   LABELS unit oracle)
  if(TARGET balance_io)  # test 8 parses the stabiliplus contact sets with it
    target_link_libraries(test_region_oracle PRIVATE balance_io)
    target_compile_definitions(test_region_oracle PRIVATE BALANCE_HAVE_IO)
  endif()
  balance_add_test(test_region_properties SOURCES test_region_properties.cpp
                   LIBS ${GLPK_LIB} LABELS unit oracle)
endif()
# compute_region() never allocates after make_balance_data() (alloc_counter hook and
# EIGEN_RUNTIME_NO_MALLOC).
if(BALANCE_NO_MALLOC_CHECK AND TARGET alloc_counter)
  # Built from the library's own sources with EIGEN_RUNTIME_NO_MALLOC force-included, so that
  # Eigen's run-time check covers the library's code, not only the test's. The sources compile
  # once, as the object library balance_no_malloc_objects (the library's own definitions:
  # EIGEN_NO_AUTOMATIC_RESIZING), which test_controller_no_alloc (tests/wbc/controller) links
  # too instead of compiling them again, and as unity sources (the sanitizer stage's
  # BALANCE_UNITY_BUILD; these objects serve only the no-allocation tests, whose allocations do
  # not depend on what the optimiser sees together): 11 s of CPU instead of 41 s (Release,
  # x86-64), once instead of twice.
  get_target_property(_balance_sources balance SOURCES)
  list(TRANSFORM _balance_sources PREPEND ${PROJECT_SOURCE_DIR}/balance/)
  add_library(balance_no_malloc_objects OBJECT ${_balance_sources})
  target_include_directories(balance_no_malloc_objects PUBLIC ${PROJECT_SOURCE_DIR}/balance/include)
  target_link_libraries(balance_no_malloc_objects PUBLIC Eigen3::Eigen Threads::Threads)
  tool_target_options(balance_no_malloc_objects)
  target_compile_options(balance_no_malloc_objects PRIVATE
    -include ${PROJECT_SOURCE_DIR}/tests/support/eigen_no_malloc.hpp)
  target_compile_definitions(balance_no_malloc_objects PRIVATE EIGEN_NO_AUTOMATIC_RESIZING)
  set_target_properties(balance_no_malloc_objects PROPERTIES UNITY_BUILD ON)
  add_executable(test_region_no_alloc test_region_no_alloc.cpp)
  target_link_libraries(test_region_no_alloc PRIVATE balance_no_malloc_objects alloc_counter
                        GTest::gtest_main)
  tool_target_options(test_region_no_alloc)
  target_compile_options(test_region_no_alloc PRIVATE
    -include ${PROJECT_SOURCE_DIR}/tests/support/eigen_no_malloc.hpp)
  target_compile_definitions(test_region_no_alloc PRIVATE
    BALANCE_SHARED_DIR="${BALANCE_SHARED_DIR}" BALANCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_region_no_alloc DISCOVERY_TIMEOUT 120
                       PROPERTIES LABELS "unit:noalloc")
  balance_test_programs(unit:noalloc test_region_no_alloc)
endif()

# Incremental 3D convex hull (balance/src/convex_hull3.cpp): invariants after every insertion,
# duality, facets; qhull (test-only) as the independent oracle of vertex sets and volumes.
if(BALANCE_ORACLE_TESTS)
  find_library(QHULL_R_LIB qhull_r REQUIRED)
  find_path(QHULL_R_INCLUDE_DIR libqhull_r/qhull_ra.h HINTS /usr/include REQUIRED)
  balance_add_test(test_convex_hull3 SOURCES test_convex_hull3.cpp LIBS ${QHULL_R_LIB}
                   LABELS unit oracle)
  target_include_directories(test_convex_hull3 PRIVATE ${QHULL_R_INCLUDE_DIR})
  target_compile_definitions(test_convex_hull3 PRIVATE BALANCE_HAVE_QHULL)
else()
  balance_add_test(test_convex_hull3 SOURCES test_convex_hull3.cpp LABELS unit)
endif()

# The projection method's volume measure (internal): analytic volumes and Monte Carlo.
balance_add_test(test_projection_volume_measure SOURCES test_projection_volume_measure.cpp
                 LABELS unit)
target_include_directories(test_projection_volume_measure PRIVATE ${PROJECT_SOURCE_DIR}/balance/src)

# Queries, contact ramps, the worker thread and its triple buffers.
if(TARGET alloc_counter)
  balance_add_test(test_region_runtime SOURCES test_region_runtime.cpp LIBS alloc_counter
                   LABELS unit)
endif()

# Random-stance families against the GLPK oracle (issue 12): test_region_families, 1000
# stances (about 140 s of CPU; labels unit:oracle:slow, so not in the sanitizer run), and the full
# 10^4 as test_region_families_long, label `long`, registered only with -DBALANCE_LONG_TESTS=ON
# (and excluded by `ctest -LE long`). One CTest test each (not discovered) for the timeout.
option(BALANCE_LONG_TESTS "Register the long tests (10^4-stance family test, label long)" OFF)
if(BALANCE_ORACLE_TESTS)
  add_executable(test_region_families test_region_families.cpp)
  target_link_libraries(test_region_families PRIVATE balance GTest::gtest_main ${GLPK_LIB})
  tool_target_options(test_region_families)
  add_test(NAME test_region_families COMMAND test_region_families)
  set_tests_properties(test_region_families PROPERTIES LABELS "unit:oracle:slow" TIMEOUT 3600)
  if(BALANCE_LONG_TESTS)
    add_test(NAME test_region_families_long COMMAND test_region_families)
    set_tests_properties(test_region_families_long PROPERTIES LABELS long
                         ENVIRONMENT BALANCE_FAMILY_STANCES=10000 TIMEOUT 36000)
  endif()
endif()
