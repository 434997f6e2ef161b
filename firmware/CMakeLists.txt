# firmware: the 5 ms control loop (the only folder that chooses a HAL backend).

# --- Logging --------------------------------------------------------------------------------
# firmware_log: per-tick records and region snapshots (POD), the SPSC ring the control thread
# pushes them into (wait-free, no allocation), and the CSV writer thread (allocates in start()
# only). Real-time flags for all of it: the control thread calls push().
add_library(firmware_log
  src/log_writer.cpp
)
target_include_directories(firmware_log PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(firmware_log PUBLIC Threads::Threads)
rt_target_options(firmware_log)
include(${CMAKE_CURRENT_SOURCE_DIR}/estimator.cmake)
