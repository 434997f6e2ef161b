# Fuzz target of the CAN protocol decoders (libFuzzer, clang from Debian: clang and
# libclang-rt-14-dev). Built with clang directly from the protocol sources, whatever the
# project's compiler, with -fsanitize=fuzzer,address,undefined; registered as the ctest
# `fuzz_can_decode` (label unit:fuzz): a bounded, deterministic run (-runs, -seed=1) from the
# seed corpus in corpus/ (valid frames of every kind), copied first to a scratch directory so
# the checked-in corpus is never modified.
if(CMAKE_CROSSCOMPILING OR NOT DEFINED HAL_CAN_PROTOCOL_SOURCES)
  return()
endif()
find_program(BALANCE_FUZZ_CLANGXX NAMES clang++-14 clang++)
if(NOT BALANCE_FUZZ_CLANGXX)
  message(STATUS "clang++ not found: fuzz_can_decode not built")
  return()
endif()
# libFuzzer's runtime is a separate Debian package: check that it links.
set(_probe_dir ${CMAKE_CURRENT_BINARY_DIR}/probe)
file(MAKE_DIRECTORY ${_probe_dir})
file(WRITE ${_probe_dir}/probe.cpp
  "#include <cstddef>\n#include <cstdint>\n"
  "extern \"C\" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }\n")
execute_process(
  COMMAND ${BALANCE_FUZZ_CLANGXX} -fsanitize=fuzzer,address,undefined ${_probe_dir}/probe.cpp
          -o ${_probe_dir}/probe
  RESULT_VARIABLE _probe_result OUTPUT_QUIET ERROR_QUIET)
if(NOT _probe_result EQUAL 0)
  message(STATUS "${BALANCE_FUZZ_CLANGXX} cannot link libFuzzer: fuzz_can_decode not built")
  return()
endif()

set(_fuzz_exe ${CMAKE_CURRENT_BINARY_DIR}/fuzz_can_decode)
set(_fuzz_sources ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_can_decode.cpp ${HAL_CAN_PROTOCOL_SOURCES})
# One clang invocation builds the whole program: rebuild when any protocol header changes.
file(GLOB _fuzz_headers CONFIGURE_DEPENDS ${HAL_CAN_PROTOCOL_INCLUDE_DIR}/hal/can/*.hpp
     ${HAL_CAN_PROTOCOL_INCLUDE_DIR}/../src/can/*.hpp)
add_custom_command(
  OUTPUT ${_fuzz_exe}
  COMMAND ${BALANCE_FUZZ_CLANGXX} -std=c++20 -O1 -g -fno-omit-frame-pointer
          -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-exceptions
          -fno-rtti -Wall -Wextra -Werror -I${HAL_CAN_PROTOCOL_INCLUDE_DIR} ${_fuzz_sources}
          -o ${_fuzz_exe}
  DEPENDS ${_fuzz_sources} ${_fuzz_headers}
  COMMENT "Building the libFuzzer target fuzz_can_decode with ${BALANCE_FUZZ_CLANGXX}"
  VERBATIM)
add_custom_target(fuzz_can_decode_build ALL DEPENDS ${_fuzz_exe})

add_test(NAME fuzz_can_decode
  COMMAND ${CMAKE_COMMAND} -DFUZZER=${_fuzz_exe} -DSEEDS=${CMAKE_CURRENT_SOURCE_DIR}/corpus
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/corpus-work -DRUNS=1000000
          -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
set_tests_properties(fuzz_can_decode PROPERTIES LABELS "unit:fuzz" TIMEOUT 120)
balance_test_programs(unit:fuzz fuzz_can_decode_build)
