# balance: the multi-contact CoM balance region (real-time library, no dependency on our
# other folders).
add_library(balance
  src/problem.cpp
  src/lp_solver.cpp
  src/lp_basis.cpp
  src/lp_simplex_step.cpp
  src/lp_dense_rows.cpp
  src/convex_hull3.cpp
  src/hull_predicates.cpp
  src/hull_insertion.cpp
  src/hull_facets.cpp
  src/hull_check.cpp
  src/lp_projection_sweep.cpp
  src/equilibrium_lp.cpp
  src/polygon2.cpp
  src/cross_section.cpp
  src/region_assembly.cpp
  src/exact_region.cpp
  src/projection_region.cpp
  src/projection_volume_measure.cpp
  src/projection_support_lp.cpp
  src/balance_region.cpp
  src/region_queries.cpp
  src/contact_transition.cpp
  src/region_worker.cpp
  src/section_thread.cpp
)
target_include_directories(balance PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(balance PUBLIC Eigen3::Eigen Threads::Threads)
rt_target_options(balance)

if(BALANCE_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
