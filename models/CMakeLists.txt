# Robot descriptions shipped with the product (ours) and their C++ helpers.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/hrp4.cpp)
  add_library(hrp4_description src/hrp4.cpp)
  target_include_directories(hrp4_description PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(hrp4_description PUBLIC wbc wbc_loaders)
  target_compile_definitions(hrp4_description PRIVATE
    HRP4_DESCRIPTION_DIR="${CMAKE_CURRENT_SOURCE_DIR}/hrp4")
  rt_target_options(hrp4_description)
endif()
