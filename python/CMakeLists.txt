# The hrp4_balance Python module (pybind11, Debian pybind11-dev), for the system's python3
# (/usr/bin/python3 unless Python3_EXECUTABLE says otherwise: a pyenv or venv python3 first
# on PATH is not the one Debian's pybind11 and numpy are for). Not real-time code: built with
# exceptions and RTTI. Installed as <prefix>/lib/python3.X/dist-packages/hrp4_balance/.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The python3 the module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT Python3_Development.Module_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "The Python module needs python3-dev and pybind11-dev (for "
                      "${Python3_EXECUTABLE}): install them (scripts/install-deps.sh) or "
                      "configure with -DBALANCE_BUILD_PYTHON=OFF")
endif()

# The module is a shared object: the static libraries it links must be position-independent.
set_target_properties(balance balance_io PROPERTIES POSITION_INDEPENDENT_CODE ON)

pybind11_add_module(_hrp4_balance MODULE NO_EXTRAS src/hrp4_balance_module.cpp)
target_link_libraries(_hrp4_balance PRIVATE balance_io balance)
target_compile_definitions(_hrp4_balance PRIVATE HRP4_BALANCE_VERSION="${PROJECT_VERSION}")
tool_target_options(_hrp4_balance)
# The build tree's package: <build>/python/hrp4_balance/ (PYTHONPATH=<build>/python).
set(BALANCE_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "")
set_target_properties(_hrp4_balance PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${BALANCE_PYTHON_BUILD_DIR}/hrp4_balance)
configure_file(hrp4_balance/__init__.py ${BALANCE_PYTHON_BUILD_DIR}/hrp4_balance/__init__.py
               COPYONLY)

set(BALANCE_PYTHON_INSTALL_DIR
    lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages
    CACHE STRING "Where the hrp4_balance Python package is installed (relative to the prefix)")
install(TARGETS _hrp4_balance LIBRARY DESTINATION ${BALANCE_PYTHON_INSTALL_DIR}/hrp4_balance)
install(FILES hrp4_balance/__init__.py DESTINATION ${BALANCE_PYTHON_INSTALL_DIR}/hrp4_balance)
