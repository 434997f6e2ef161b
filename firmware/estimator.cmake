# firmware_estimator: the floating-base state estimator (hal::Readings -> wbc q, v, contacts,
# measured wrenches). Runs in the control step: real-time flags, no allocation after configure.
add_library(firmware_estimator
  src/state_estimator.cpp
)
target_include_directories(firmware_estimator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(firmware_estimator PUBLIC wbc hal)
rt_target_options(firmware_estimator)
