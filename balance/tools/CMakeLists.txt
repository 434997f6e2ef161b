# Tools: the contact-set I/O library (JSON, stabiliplus XML, SVG) and the balance-region
# command-line program. Not real-time: exceptions allowed, same warnings.
find_package(nlohmann_json 3.2 REQUIRED)

include(${PROJECT_SOURCE_DIR}/toolchain/tinyxml2.cmake)

add_library(balance_io STATIC
  contact_set_io.cpp
  contact_set_json.cpp
  contact_set_xml.cpp
  svg_writer.cpp
)
target_include_directories(balance_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(balance_io
  PUBLIC balance
  PRIVATE nlohmann_json::nlohmann_json tinyxml2::tinyxml2)
tool_target_options(balance_io)
# GCC 12 reports a false -Wrestrict on `"literal" + std::string` (GCC bug 105651) once the
# message helpers are inlined across the readers.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(balance_io PRIVATE -Wno-restrict)
endif()

# The command line: CLI11 through program_cli (cli/program_cli.hpp, shared by the three programs);
# the region JSON: nlohmann-json (the library balance itself depends on neither).
include(${PROJECT_SOURCE_DIR}/cli/program_cli.cmake)
add_executable(balance-region balance_region_main.cpp)
target_link_libraries(balance-region PRIVATE balance_io balance program_cli
                      nlohmann_json::nlohmann_json)
tool_target_options(balance-region)
