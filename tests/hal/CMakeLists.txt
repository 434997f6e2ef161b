# hal/: the lifecycle state machine and the command checks.
balance_add_test(test_hal_lifecycle SOURCES test_hal_lifecycle.cpp LIBS hal LABELS unit)
# The absolute-deadline timer (CLOCK_MONOTONIC): hard properties only, no wall-clock bounds.
balance_add_test(test_deadline_timer SOURCES test_deadline_timer.cpp LIBS hal LABELS unit)

# The CAN backend's tests, one file per part (the vcan tests that need a CAN kernel are in
# tests/vcan).
include(${CMAKE_CURRENT_SOURCE_DIR}/can_protocol.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/socketcan.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/can_master.cmake)
