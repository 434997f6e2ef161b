# Oracle tests of wbc/dynamics against independent rigid-body engines (test-only libraries:
# MuJoCo and ODE; the product never links them). The tests convert each URDF themselves
# (urdf_tree.cpp, tinyxml2), independently of wbc::load_urdf_file.
if(BALANCE_ORACLE_TESTS)
  include(${PROJECT_SOURCE_DIR}/toolchain/tinyxml2.cmake)
  find_library(MUJOCO_LIB mujoco REQUIRED)
  find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
  find_library(ODE_LIB ode REQUIRED)
  find_path(ODE_INCLUDE_DIR ode/ode.h REQUIRED)

  # The test-side URDF tree and the MuJoCo converter, compiled once for the three tests (each
  # compiled them again: 2 x 6 s of CPU in the host build, 2 x 10 s in the sanitizer stage). They
  # link wbc as the tests do, so they see the same EIGEN_* definitions.
  add_library(wbc_oracle_urdf_tree STATIC urdf_tree.cpp)
  target_link_libraries(wbc_oracle_urdf_tree PUBLIC wbc tinyxml2::tinyxml2)
  target_compile_definitions(wbc_oracle_urdf_tree PUBLIC EIGEN_NO_AUTOMATIC_RESIZING)
  tool_target_options(wbc_oracle_urdf_tree)
  add_library(wbc_oracle_mujoco STATIC mujoco_oracle.cpp)
  target_link_libraries(wbc_oracle_mujoco PUBLIC wbc_oracle_urdf_tree ${MUJOCO_LIB})
  target_include_directories(wbc_oracle_mujoco PUBLIC ${MUJOCO_INCLUDE_DIR})
  tool_target_options(wbc_oracle_mujoco)

  # The oracle set-up itself: converter vs test-side kinematics, MuJoCo vs ODE.
  wbc_add_test(wbc_oracle_setup_test
    SOURCES mujoco_converter_test.cpp oracle_cross_test.cpp
    LIBS wbc_oracle_mujoco ${ODE_LIB} LABELS unit oracle)
  target_include_directories(wbc_oracle_setup_test PRIVATE ${ODE_INCLUDE_DIR})

  wbc_add_test(wbc_mujoco_dynamics_test
    SOURCES mujoco_dynamics_test.cpp
    LIBS wbc_loaders wbc_oracle_mujoco LABELS unit oracle)

  wbc_add_test(wbc_ode_dynamics_test
    SOURCES ode_dynamics_test.cpp
    LIBS wbc_loaders wbc_oracle_urdf_tree ${ODE_LIB} LABELS unit oracle)
  target_include_directories(wbc_ode_dynamics_test PRIVATE ${ODE_INCLUDE_DIR})
endif()
