# Model basics and the configure-time loaders (URDF, RSDF).
if(NOT WBC_BUILD_LOADERS)
  return()
endif()

wbc_add_test(wbc_model_test
  SOURCES model_test.cpp urdf_errors_test.cpp rsdf_test.cpp
  LIBS wbc_loaders tinyxml2::tinyxml2
  LABELS unit)
# GCC 12 reports a false -Wrestrict on `"literal" + std::string` (GCC bug 105651).
# With the precompiled header (BALANCE_TEST_PCH, cmake/test_build_speed.cmake) at -O3 (Release)
# it also reports a false -Wstringop-overflow and -Warray-bounds in std::string's copy
# (char_traits.h): no precompiled header there.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(wbc_model_test PRIVATE -Wno-restrict)
  if(CMAKE_BUILD_TYPE STREQUAL "Release")
    set_property(TARGET wbc_model_test PROPERTY BALANCE_TEST_NO_PCH ON)
  endif()
endif()

# Independent URDF parser as the oracle (Debian liburdfdom-dev; test only).
find_path(URDFDOM_INCLUDE_DIR urdf_parser/urdf_parser.h)
find_library(URDFDOM_MODEL_LIBRARY urdfdom_model)
if(URDFDOM_INCLUDE_DIR AND URDFDOM_MODEL_LIBRARY)
  wbc_add_test(wbc_urdf_oracle_test
    SOURCES urdf_oracle_test.cpp
    LIBS wbc_loaders tinyxml2::tinyxml2 ${URDFDOM_MODEL_LIBRARY}
    LABELS unit)
  target_include_directories(wbc_urdf_oracle_test SYSTEM PRIVATE ${URDFDOM_INCLUDE_DIR})
else()
  message(WARNING "liburdfdom not found: the URDF oracle test is not built")
endif()
