# firmware/: the control loop's logging (ring, CSV writer, plot script).
balance_add_test(test_log_ring SOURCES test_log_ring.cpp
  LIBS firmware_log alloc_counter Threads::Threads LABELS unit)
balance_add_test(test_log_writer SOURCES test_log_writer.cpp
  LIBS firmware_log alloc_counter LABELS unit)
balance_add_test(test_log_plot SOURCES test_log_plot.cpp LIBS firmware_log LABELS unit)
include(${CMAKE_CURRENT_SOURCE_DIR}/estimator.cmake)
# The control loop (firmware_app) running scenario 1 on the simulation.
if(TARGET firmware_app)
  # Whole scenarios in closed loop with the simulator (tens of seconds each): not in the
  # sanitizer and cross stages of scripts/test.sh (label slow).
  balance_add_test(test_scenario SOURCES test_scenario.cpp LIBS firmware_app LABELS unit slow)
endif()
