# The hrp4_balance Python module, from CTest with the python3 it is built for (label python):
# against balance-region's JSON output on the same inputs and against analytic regions / SciPy.
add_test(NAME python_hrp4_balance
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_hrp4_balance.py
          $<TARGET_FILE:balance-region> ${PROJECT_SOURCE_DIR})
set_tests_properties(python_hrp4_balance PROPERTIES LABELS python
  ENVIRONMENT "PYTHONPATH=${BALANCE_PYTHON_BUILD_DIR}")
