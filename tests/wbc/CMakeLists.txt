# Tests of wbc/: one folder per part.
function(wbc_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  balance_add_test(${name} SOURCES ${T_SOURCES} LIBS wbc ${T_LIBS} LABELS ${T_LABELS})
  target_compile_definitions(${name} PRIVATE WBC_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
endfunction()

foreach(part qp model hrp4 dynamics oracle controller)
  add_subdirectory(${part})
endforeach()
