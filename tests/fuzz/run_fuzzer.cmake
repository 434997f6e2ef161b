# Runs a libFuzzer binary for a bounded, deterministic amount of work: a fresh scratch corpus
# (new inputs are written there, never into the checked-in seeds), -seed=1, -runs=RUNS.
# SEEDS: seed directories separated by '|'; MAX_LEN: the longest input (bytes).
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
string(REPLACE "|" ";" seed_dirs "${SEEDS}")
execute_process(
  COMMAND ${FUZZER} -seed=1 -runs=${RUNS} -max_len=${MAX_LEN} -print_final_stats=1
          -artifact_prefix=${WORK}/ ${WORK} ${seed_dirs}
  RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "fuzzer failed (${result}): see the report above")
endif()
