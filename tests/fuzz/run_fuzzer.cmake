# Runs a libFuzzer binary for a bounded, deterministic amount of work: a fresh scratch corpus
# (new inputs are written there, never into the checked-in seeds), -seed=1, -runs=RUNS.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(
  COMMAND ${FUZZER} -seed=1 -runs=${RUNS} -max_len=80 -print_final_stats=1
          -artifact_prefix=${WORK}/ ${WORK} ${SEEDS}
  RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "fuzzer failed (${result}): see the report above")
endif()
