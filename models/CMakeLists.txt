# Robot descriptions shipped with the product (ours) and their C++ helpers.

# hrp4_data_path: finds the installed data (share/hrp4_balance) from the running program's
# location (hrp4/data_dir.hpp). Also the include path of the header-only hrp4/half_sitting.hpp.
add_library(hrp4_data_path src/data_dir.cpp)
target_include_directories(hrp4_data_path PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
rt_target_options(hrp4_data_path)

if(WBC_BUILD_LOADERS)
  # hrp4/hrp4.hpp (the bundled HRP-4's names and loader) and hrp4/robot_config.hpp (any robot
  # from a folder: URDF + RSDF + <name>.robot.xml, hrp4-controller --robot DIR).
  add_library(hrp4_description src/hrp4.cpp src/robot_config.cpp)
  target_link_libraries(hrp4_description PUBLIC hrp4_data_path wbc wbc_loaders
                                         PRIVATE tinyxml2::tinyxml2)
  rt_target_options(hrp4_description)
endif()
