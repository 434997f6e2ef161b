# program_cli: the shared command line of the three programs (cli/program_cli.hpp) on CLI11
# (Debian's libcli11-dev, header-only), with the project version as HRP4_BALANCE_VERSION.
# Included by the programs' folders only (the real-time libraries never see CLI11: it throws).
# Normal targets are global: each program's folder includes this file.
include_guard(GLOBAL)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp)
if(NOT CLI11_INCLUDE_DIR)
  message(FATAL_ERROR "CLI11 (Debian's libcli11-dev) not found: the programs' command line needs "
                      "it (bash scripts/install-deps.sh --product), or configure with "
                      "-DCLI11_INCLUDE_DIR=<the directory holding CLI/CLI.hpp>")
endif()
add_library(program_cli INTERFACE)
target_include_directories(program_cli INTERFACE ${CMAKE_CURRENT_LIST_DIR})
target_include_directories(program_cli SYSTEM INTERFACE ${CLI11_INCLUDE_DIR})
target_compile_definitions(program_cli INTERFACE HRP4_BALANCE_VERSION="${PROJECT_VERSION}")
