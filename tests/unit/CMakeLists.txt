balance_add_test(test_fixed_vector SOURCES test_fixed_vector.cpp LABELS unit)
