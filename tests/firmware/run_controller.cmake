# Runs hrp4-controller once and checks its command-line contract (like tests/cli/run_cli.cmake):
#   cmake -DEXE=... -DARGS="a|b|c" -DEXPECT_RC=N[|M] [-DWORK_DIR=d] [-DSTDERR_REGEX=re]
#         [-DSTDOUT_REGEX=re] [-DCHECK="python|script|args..."] -P run_controller.cmake
# WORK_DIR is emptied first. The exit code must be EXPECT_RC (a crash is not a number); with
# exit code 2 (bad arguments) or a run that could not start, stdout is empty and stderr says
# why. CHECK, if given, is run afterwards and must exit 0 (the JSON summary check).
cmake_minimum_required(VERSION 3.22)

if(WORK_DIR)
  file(REMOVE_RECURSE "${WORK_DIR}")
  file(MAKE_DIRECTORY "${WORK_DIR}")
endif()
string(REPLACE "|" ";" args "${ARGS}")

execute_process(COMMAND "${EXE}" ${args}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 600)

set(report "command: ${EXE} ${args}\nexit: ${rc}\n--- stdout ---\n${out}\n--- stderr ---\n${err}")

# EXPECT_RC may list several codes: "0|1" (a perturbed run completes or stops safely).
string(REPLACE "|" ";" expect_rcs "${EXPECT_RC}")
if(NOT "${rc}" IN_LIST expect_rcs)
  message(FATAL_ERROR "expected exit code ${EXPECT_RC}\n${report}")
endif()
if(NOT rc EQUAL 0 AND NOT "${out}" MATCHES "^scenario ")
  # Not a run that printed its summary (a fault does): nothing on stdout, the reason on stderr.
  if(NOT "${out}" STREQUAL "")
    message(FATAL_ERROR "stdout must be empty on error\n${report}")
  endif()
  if("${err}" STREQUAL "")
    message(FATAL_ERROR "stderr must explain the error\n${report}")
  endif()
endif()
if(DEFINED STDERR_REGEX AND NOT "${STDERR_REGEX}" STREQUAL "")
  if(NOT "${err}" MATCHES "${STDERR_REGEX}")
    message(FATAL_ERROR "stderr does not match '${STDERR_REGEX}'\n${report}")
  endif()
endif()
if(DEFINED STDOUT_REGEX AND NOT "${STDOUT_REGEX}" STREQUAL "")
  if(NOT "${out}" MATCHES "${STDOUT_REGEX}")
    message(FATAL_ERROR "stdout does not match '${STDOUT_REGEX}'\n${report}")
  endif()
endif()

if(CHECK)
  string(REPLACE "|" ";" check "${CHECK}")
  execute_process(COMMAND ${check} RESULT_VARIABLE crc OUTPUT_VARIABLE cout ERROR_VARIABLE cerr
                  TIMEOUT 120)
  if(NOT crc EQUAL 0)
    message(FATAL_ERROR "check failed (${crc}): ${check}\n${cout}${cerr}\n${report}")
  endif()
  message(STATUS "${cout}")
endif()
