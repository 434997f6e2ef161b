# wbc: rigid-body model and dynamics, our QP solver, and the whole-body QP controller
# (real-time library; depends on balance/ only).
add_library(wbc
  src/model.cpp
  src/dynamics.cpp
  src/qp_solver.cpp
  src/qp_factorization.cpp
  src/qp_drop.cpp
  src/qp_initial_set.cpp
  src/controller.cpp
  src/controller_build_qp.cpp
  src/balance_problem.cpp
)
target_include_directories(wbc PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(wbc PUBLIC balance Eigen3::Eigen)
rt_target_options(wbc)
# The QP's inequality matrix (400 x 160 doubles) is one fixed-capacity object: allow it (it
# lives in the heap-allocated workspace, never on a thread stack). PUBLIC on purpose: every
# translation unit that includes wbc/qp_solver.hpp after Eigen must see it, or Eigen's static
# size check rejects the type (a compile-time limit only: no effect on layout or ABI).
target_compile_definitions(wbc PUBLIC EIGEN_STACK_ALLOCATION_LIMIT=524288)

# Configure-time loaders: the project's one URDF reader (its file-order document, which the
# programs also turn into the simulator's robot), the Model built from it, and the RSDF
# surfaces. tinyxml2, may allocate, never in the loop.
if(WBC_BUILD_LOADERS)
  include(${PROJECT_SOURCE_DIR}/toolchain/tinyxml2.cmake)
  add_library(wbc_loaders
    src/urdf_document.cpp
    src/urdf_loader.cpp
    src/surfaces.cpp
  )
  target_link_libraries(wbc_loaders PUBLIC wbc PRIVATE tinyxml2::tinyxml2)
  rt_target_options(wbc_loaders)
endif()
