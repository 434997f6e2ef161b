# hal/: the lifecycle state machine and the command checks.
balance_add_test(test_hal_lifecycle SOURCES test_hal_lifecycle.cpp LIBS hal LABELS unit)
