# Tools: the contact-set I/O library (JSON, stabiliplus XML, SVG) and the balance-region
# command-line program. Not real-time: exceptions allowed, same warnings.
find_package(nlohmann_json 3.2 REQUIRED)

find_package(tinyxml2 CONFIG QUIET)
if(TARGET tinyxml2::tinyxml2)
  # Visible to the tests too (they parse the SVG output with it).
  set_target_properties(tinyxml2::tinyxml2 PROPERTIES IMPORTED_GLOBAL TRUE)
else()
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(TINYXML2 QUIET IMPORTED_TARGET GLOBAL tinyxml2)
  endif()
  if(TARGET PkgConfig::TINYXML2)
    add_library(tinyxml2::tinyxml2 ALIAS PkgConfig::TINYXML2)
  else()
    find_path(TINYXML2_INCLUDE_DIR tinyxml2.h REQUIRED)
    find_library(TINYXML2_LIBRARY tinyxml2 REQUIRED)
    add_library(tinyxml2::tinyxml2 UNKNOWN IMPORTED GLOBAL)
    set_target_properties(tinyxml2::tinyxml2 PROPERTIES
      IMPORTED_LOCATION ${TINYXML2_LIBRARY}
      INTERFACE_INCLUDE_DIRECTORIES ${TINYXML2_INCLUDE_DIR})
  endif()
endif()

add_library(balance_io STATIC
  contact_set_io.cpp
  svg_writer.cpp
)
target_include_directories(balance_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(balance_io
  PUBLIC balance
  PRIVATE nlohmann_json::nlohmann_json tinyxml2::tinyxml2)
tool_target_options(balance_io)

add_executable(balance-region balance_region_main.cpp)
target_link_libraries(balance-region PRIVATE balance_io balance)
tool_target_options(balance-region)
