# libFuzzer targets (clang from Debian: clang and libclang-rt-14-dev), built with clang directly
# from the sources they exercise, whatever the project's compiler, with
# -fsanitize=fuzzer,address,undefined (leaks included: ASan's leak check runs at exit):
#   fuzz_can_decode   the CAN protocol decoders (hal_can_protocol), seeds corpus-can/
#   fuzz_contact_set  the JSON and stabiliplus XML contact-set readers (balance/tools), seeds
#                     corpus-contact-set/ and the JSON files of tests/data
#   fuzz_urdf         the URDF reader and the Model built from it (wbc/src/urdf_document.cpp,
#                     wbc/src/urdf_loader.cpp), seeds corpus-urdf/ and models/hrp4/hrp4.urdf
#   fuzz_rsdf         the RSDF surface loader (wbc/src/surfaces.cpp) against models/hrp4,
#                     seeds corpus-rsdf/ and models/hrp4/hrp4.rsdf
#   fuzz_scenario_file  the scenario file reader (firmware/src/scenario_file.cpp), seeds
#                     corpus-scenario/ and firmware/scenarios/
# Each run is bounded and deterministic (-runs, -seed=1) from its seeds, copied first to a
# scratch directory so that the checked-in corpora are never modified (run_fuzzer.cmake).
# Default run: ctest `fuzz_<name>` (label unit:fuzz), a short run. With -DBALANCE_FUZZ_LONG=ON
# also `fuzz_<name>_long` (label fuzz-long): 10^6 executions each (scripts/test-hardening.sh),
# for the targets whose default run is shorter.
if(CMAKE_CROSSCOMPILING)
  return()
endif()
option(BALANCE_FUZZ_LONG "Register the 10^6-execution fuzz runs (label fuzz-long)" OFF)
find_program(BALANCE_FUZZ_CLANGXX NAMES clang++-14 clang++)
if(NOT BALANCE_FUZZ_CLANGXX)
  message(STATUS "clang++ not found: fuzz targets not built")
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
  message(STATUS "${BALANCE_FUZZ_CLANGXX} cannot link libFuzzer: fuzz targets not built")
  return()
endif()

# _fuzz_object(SRC FLAGS... ): the object of SRC compiled by clang with the fuzz targets'
# options and FLAGS, in _fuzz_object_out. One rule per source and flags: targets that share a
# source with the same flags (fuzz_urdf and fuzz_rsdf: the URDF reader and the Model) link the
# same object instead of compiling it again. Header dependencies from clang's depfile.
function(_fuzz_object src)
  string(MD5 _key "${src};${ARGN}")
  string(SUBSTRING ${_key} 0 12 _key)
  get_filename_component(_name ${src} NAME_WE)
  set(_obj ${CMAKE_CURRENT_BINARY_DIR}/objects/${_name}-${_key}.o)
  get_property(_known DIRECTORY PROPERTY _fuzz_objects)
  if(NOT _obj IN_LIST _known)
    set_property(DIRECTORY APPEND PROPERTY _fuzz_objects ${_obj})
    add_custom_command(
      OUTPUT ${_obj}
      COMMAND ${BALANCE_FUZZ_CLANGXX} -std=c++20 -O1 -g -fno-omit-frame-pointer
              -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -Wall -Wextra
              -Werror ${ARGN} -MD -MF ${_obj}.d -c ${src} -o ${_obj}
      DEPENDS ${src}
      DEPFILE ${_obj}.d
      COMMENT "Compiling ${_name} for the libFuzzer targets with ${BALANCE_FUZZ_CLANGXX}"
      VERBATIM)
  endif()
  set(_fuzz_object_out ${_obj} PARENT_SCOPE)
endfunction()

# add_fuzzer(NAME SOURCES ... FLAGS ... MAIN_FLAGS ... LIBS ... SEEDS dir... MAX_LEN n
#            SHORT_RUNS n [NO_EXCEPTIONS]): the first source is the fuzzer's own (MAIN_FLAGS: for
# it alone); each source compiles to its own object (_fuzz_object).
function(add_fuzzer name)
  cmake_parse_arguments(F "NO_EXCEPTIONS" "MAX_LEN;SHORT_RUNS" "SOURCES;FLAGS;MAIN_FLAGS;LIBS;SEEDS"
                        ${ARGN})
  set(_exe ${CMAKE_CURRENT_BINARY_DIR}/${name})
  set(_eh)
  if(F_NO_EXCEPTIONS)
    set(_eh -fno-exceptions -fno-rtti)
  endif()
  set(_objects)
  set(_main_flags ${F_MAIN_FLAGS})
  foreach(_source ${F_SOURCES})
    _fuzz_object(${_source} ${_eh} ${F_FLAGS} ${_main_flags})
    list(APPEND _objects ${_fuzz_object_out})
    set(_main_flags)
  endforeach()
  add_custom_command(
    OUTPUT ${_exe}
    COMMAND ${BALANCE_FUZZ_CLANGXX} -fsanitize=fuzzer,address,undefined ${_objects} ${F_LIBS}
            -o ${_exe}
    DEPENDS ${_objects}
    COMMENT "Linking the libFuzzer target ${name} with ${BALANCE_FUZZ_CLANGXX}"
    VERBATIM)
  add_custom_target(${name}_build ALL DEPENDS ${_exe})
  balance_test_programs(unit:fuzz ${name}_build)
  string(REPLACE ";" "|" _seeds "${F_SEEDS}")
  set(_run ${CMAKE_COMMAND} -DFUZZER=${_exe} "-DSEEDS=${_seeds}" -DMAX_LEN=${F_MAX_LEN})
  add_test(NAME ${name}
    COMMAND ${_run} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${name}-work -DRUNS=${F_SHORT_RUNS}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
  set_tests_properties(${name} PROPERTIES LABELS "unit:fuzz" TIMEOUT 300)
  if(BALANCE_FUZZ_LONG AND F_SHORT_RUNS LESS 1000000)
    add_test(NAME ${name}_long
      COMMAND ${_run} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${name}-long-work -DRUNS=1000000
              -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
    set_tests_properties(${name}_long PROPERTIES LABELS "fuzz-long" TIMEOUT 14400)
  endif()
endfunction()

if(DEFINED HAL_CAN_PROTOCOL_SOURCES)
  # Cheap (about 10 us per input): the full 10^6 executions in the default run.
  add_fuzzer(fuzz_can_decode NO_EXCEPTIONS
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_can_decode.cpp ${HAL_CAN_PROTOCOL_SOURCES}
    FLAGS -I${HAL_CAN_PROTOCOL_INCLUDE_DIR}
    SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus-can
    MAX_LEN 80 SHORT_RUNS 1000000)
endif()

# The readers are configure-time tool code (they allocate; nlohmann_json throws inside the
# contact-set reader, which catches): exceptions on. tinyxml2 is Debian's (not instrumented).
find_library(BALANCE_FUZZ_TINYXML2 tinyxml2)
find_path(BALANCE_FUZZ_NLOHMANN nlohmann/json.hpp)
find_path(BALANCE_FUZZ_EIGEN Eigen/Core PATH_SUFFIXES eigen3)
if(NOT BALANCE_FUZZ_TINYXML2 OR NOT BALANCE_FUZZ_NLOHMANN OR NOT BALANCE_FUZZ_EIGEN)
  message(STATUS "tinyxml2, nlohmann_json or Eigen not found: reader fuzz targets not built")
  return()
endif()
set(_src ${PROJECT_SOURCE_DIR})
set(_reader_flags -I${_src}/balance/include -I${_src}/wbc/include -I${BALANCE_FUZZ_EIGEN}
    -I${BALANCE_FUZZ_NLOHMANN} -DEIGEN_STACK_ALLOCATION_LIMIT=524288)

add_fuzzer(fuzz_contact_set
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_contact_set.cpp
          ${_src}/balance/tools/contact_set_io.cpp ${_src}/balance/tools/contact_set_json.cpp
          ${_src}/balance/tools/contact_set_xml.cpp ${_src}/balance/src/problem.cpp
  FLAGS ${_reader_flags} -I${_src}/balance/tools
  LIBS ${BALANCE_FUZZ_TINYXML2}
  SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus-contact-set ${_src}/tests/data ${_src}/tests/cli/inputs
  MAX_LEN 4096 SHORT_RUNS 20000)

add_fuzzer(fuzz_urdf
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_urdf.cpp ${_src}/wbc/src/urdf_document.cpp
          ${_src}/wbc/src/urdf_loader.cpp
          ${_src}/wbc/src/model.cpp
  FLAGS ${_reader_flags}
  LIBS ${BALANCE_FUZZ_TINYXML2}
  SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus-urdf ${_src}/models/hrp4
  MAX_LEN 4096 SHORT_RUNS 20000)

add_fuzzer(fuzz_rsdf
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_rsdf.cpp ${_src}/wbc/src/surfaces.cpp
          ${_src}/wbc/src/urdf_document.cpp ${_src}/wbc/src/urdf_loader.cpp ${_src}/wbc/src/model.cpp
  FLAGS ${_reader_flags}
  MAIN_FLAGS "-DFUZZ_RSDF_MODEL=\"${_src}/models/hrp4/hrp4.urdf\""
  LIBS ${BALANCE_FUZZ_TINYXML2}
  SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus-rsdf ${_src}/models/hrp4
  MAX_LEN 4096 SHORT_RUNS 20000)

# The scenario file reader (firmware/src/scenario_file.cpp); the data-directory lookup it
# names shipped files with comes along (models/src/data_dir.cpp). Seeds: corpus-scenario/
# and the shipped firmware/scenarios/.
add_fuzzer(fuzz_scenario_file
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_scenario_file.cpp
          ${_src}/firmware/src/scenario_file.cpp ${_src}/models/src/data_dir.cpp
  FLAGS ${_reader_flags} -I${_src}/firmware/include -I${_src}/models/include
  SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus-scenario ${_src}/firmware/scenarios
  MAX_LEN 8192 SHORT_RUNS 20000)
