# Oracle tests of wbc/dynamics against independent rigid-body engines (test-only libraries:
# MuJoCo and ODE; the product never links them). The tests convert each URDF themselves
# (urdf_tree.cpp, tinyxml2), independently of wbc::load_urdf_file.
if(BALANCE_ORACLE_TESTS)
  include(${PROJECT_SOURCE_DIR}/toolchain/tinyxml2.cmake)
  find_library(MUJOCO_LIB mujoco REQUIRED)
  find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
  find_library(ODE_LIB ode REQUIRED)
  find_path(ODE_INCLUDE_DIR ode/ode.h REQUIRED)

  # The oracle set-up itself: converter vs test-side kinematics, MuJoCo vs ODE.
  wbc_add_test(wbc_oracle_setup_test
    SOURCES mujoco_converter_test.cpp oracle_cross_test.cpp mujoco_oracle.cpp urdf_tree.cpp
    LIBS ${MUJOCO_LIB} ${ODE_LIB} tinyxml2::tinyxml2 LABELS unit oracle)
  target_include_directories(wbc_oracle_setup_test PRIVATE ${MUJOCO_INCLUDE_DIR} ${ODE_INCLUDE_DIR})

  wbc_add_test(wbc_mujoco_dynamics_test
    SOURCES mujoco_dynamics_test.cpp mujoco_oracle.cpp urdf_tree.cpp
    LIBS wbc_loaders ${MUJOCO_LIB} tinyxml2::tinyxml2 LABELS unit oracle)
  target_include_directories(wbc_mujoco_dynamics_test PRIVATE ${MUJOCO_INCLUDE_DIR})

  wbc_add_test(wbc_ode_dynamics_test
    SOURCES ode_dynamics_test.cpp urdf_tree.cpp
    LIBS wbc_loaders ${ODE_LIB} tinyxml2::tinyxml2 LABELS unit oracle)
  target_include_directories(wbc_ode_dynamics_test PRIVATE ${ODE_INCLUDE_DIR})
endif()
