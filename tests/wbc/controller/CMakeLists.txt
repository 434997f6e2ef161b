# The whole-body controller on scripted HRP-4 scenes (needs our model and the loaders).
if(TARGET hrp4_description AND TARGET alloc_counter)
  wbc_add_test(test_controller SOURCES test_controller.cpp
               LIBS hrp4_description wbc_loaders alloc_counter LABELS unit)
  target_include_directories(test_controller PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()

# The no-allocation check with EIGEN_RUNTIME_NO_MALLOC compiled into the libraries' own sources.
if(BALANCE_NO_MALLOC_CHECK AND TARGET hrp4_description AND TARGET alloc_counter)
  set(_sources)
  foreach(_target balance wbc wbc_loaders hrp4_description)
    get_target_property(_dir ${_target} SOURCE_DIR)
    get_target_property(_src ${_target} SOURCES)
    list(TRANSFORM _src PREPEND ${_dir}/)
    list(APPEND _sources ${_src})
  endforeach()
  add_executable(test_controller_no_alloc test_controller_no_alloc.cpp ${_sources})
  target_include_directories(test_controller_no_alloc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
    ${PROJECT_SOURCE_DIR}/balance/include ${PROJECT_SOURCE_DIR}/wbc/include
    ${PROJECT_SOURCE_DIR}/models/include)
  target_link_libraries(test_controller_no_alloc PRIVATE Eigen3::Eigen Threads::Threads
    tinyxml2::tinyxml2 hrp4_data_path alloc_counter GTest::gtest_main)
  tool_target_options(test_controller_no_alloc)
  target_compile_options(test_controller_no_alloc PRIVATE
    -include ${PROJECT_SOURCE_DIR}/tests/support/eigen_no_malloc.hpp)
  target_compile_definitions(test_controller_no_alloc PRIVATE EIGEN_NO_AUTOMATIC_RESIZING
    EIGEN_STACK_ALLOCATION_LIMIT=524288)
  gtest_discover_tests(test_controller_no_alloc DISCOVERY_TIMEOUT 120
                       PROPERTIES LABELS "unit:noalloc")
  balance_test_programs(unit:noalloc test_controller_no_alloc)
endif()
