# The whole-body controller on scripted HRP-4 scenes (needs our model and the loaders).
if(TARGET hrp4_description AND TARGET alloc_counter)
  wbc_add_test(test_controller SOURCES test_controller.cpp
               LIBS hrp4_description wbc_loaders alloc_counter LABELS unit)
  target_include_directories(test_controller PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()

# The no-allocation check with EIGEN_RUNTIME_NO_MALLOC compiled into the libraries' own sources.
# balance's sources come compiled so from tests/unit (balance_no_malloc_objects); wbc's,
# wbc_loaders' and hrp4_description's compile here, as unity sources (one translation unit per
# library, as the sanitizer stage's BALANCE_UNITY_BUILD; these objects serve only this test,
# whose allocations do not depend on what the optimiser sees together): 31 s of CPU instead of
# 53 s (Release, x86-64).
if(BALANCE_NO_MALLOC_CHECK AND TARGET hrp4_description AND TARGET balance_no_malloc_objects)
  add_library(wbc_no_malloc_objects OBJECT)
  foreach(_target wbc wbc_loaders hrp4_description)
    get_target_property(_dir ${_target} SOURCE_DIR)
    get_target_property(_src ${_target} SOURCES)
    list(TRANSFORM _src PREPEND ${_dir}/)
    target_sources(wbc_no_malloc_objects PRIVATE ${_src})
    set_source_files_properties(${_src} TARGET_DIRECTORY wbc_no_malloc_objects
                                PROPERTIES UNITY_GROUP ${_target})
  endforeach()
  set_target_properties(wbc_no_malloc_objects PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  target_include_directories(wbc_no_malloc_objects PRIVATE ${PROJECT_SOURCE_DIR}/wbc/include
    ${PROJECT_SOURCE_DIR}/models/include)
  target_link_libraries(wbc_no_malloc_objects PRIVATE balance_no_malloc_objects
    tinyxml2::tinyxml2 hrp4_data_path)
  tool_target_options(wbc_no_malloc_objects)
  target_compile_options(wbc_no_malloc_objects PRIVATE
    -include ${PROJECT_SOURCE_DIR}/tests/support/eigen_no_malloc.hpp)
  target_compile_definitions(wbc_no_malloc_objects PRIVATE EIGEN_NO_AUTOMATIC_RESIZING
    EIGEN_STACK_ALLOCATION_LIMIT=524288)
  add_executable(test_controller_no_alloc test_controller_no_alloc.cpp)
  target_include_directories(test_controller_no_alloc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
    ${PROJECT_SOURCE_DIR}/wbc/include ${PROJECT_SOURCE_DIR}/models/include)
  target_link_libraries(test_controller_no_alloc PRIVATE wbc_no_malloc_objects
    balance_no_malloc_objects tinyxml2::tinyxml2 hrp4_data_path alloc_counter GTest::gtest_main)
  tool_target_options(test_controller_no_alloc)
  target_compile_options(test_controller_no_alloc PRIVATE
    -include ${PROJECT_SOURCE_DIR}/tests/support/eigen_no_malloc.hpp)
  target_compile_definitions(test_controller_no_alloc PRIVATE EIGEN_NO_AUTOMATIC_RESIZING
    EIGEN_STACK_ALLOCATION_LIMIT=524288)
  gtest_discover_tests(test_controller_no_alloc DISCOVERY_TIMEOUT 120
                       PROPERTIES LABELS "unit:noalloc")
  balance_test_programs(unit:noalloc test_controller_no_alloc)
endif()
