# Tests of the state estimator against the ODE simulator's ground truth (sim_physics) with the
# bundled HRP-4 model (hrp4_description).
if(TARGET firmware_estimator AND TARGET sim_physics AND TARGET hrp4_description)
  balance_add_test(test_state_estimator
    SOURCES test_state_estimator.cpp
    LIBS firmware_estimator hrp4_description sim_physics sim_robot_fixture alloc_counter
    LABELS unit)
  target_compile_definitions(test_state_estimator PRIVATE
    SIM_HRP4_URDF="${PROJECT_SOURCE_DIR}/models/hrp4/hrp4.urdf")
endif()
