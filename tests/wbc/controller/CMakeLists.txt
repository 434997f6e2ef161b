# The whole-body controller on scripted HRP-4 scenes (needs our model and the loaders).
if(TARGET hrp4_description AND TARGET alloc_counter)
  wbc_add_test(test_controller SOURCES test_controller.cpp
               LIBS hrp4_description wbc_loaders alloc_counter LABELS unit)
  target_include_directories(test_controller PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()
