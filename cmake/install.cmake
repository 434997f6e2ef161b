# The installed package: libraries exported as hrp4_balance::<name> (find_package(hrp4_balance
# CONFIG), with a version file), a pkg-config file for balance, the public headers under their
# folder names, the programs, and the data under share/hrp4_balance/ that the programs find at
# run time relative to their own location (models/include/hrp4/data_dir.hpp). Nothing here
# records a source or build path in an installed file.

set(HRP4_BALANCE_DATA_DESTINATION ${CMAKE_INSTALL_DATADIR}/hrp4_balance)
set(HRP4_BALANCE_CMAKE_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hrp4_balance)

# --- Libraries --------------------------------------------------------------------------------
# name in the package -> target. The static archives get a prefixed file name
# (libhrp4_balance*.a): "libbalance.a" or "libhal.a" in a shared prefix would clash.
set(HRP4_BALANCE_EXPORTED balance hal hal_can_protocol hal_socketcan hal_can_master wbc)
if(TARGET wbc_loaders)
  list(APPEND HRP4_BALANCE_EXPORTED wbc_loaders)
endif()
if(TARGET sim_hal)
  list(APPEND HRP4_BALANCE_EXPORTED sim_physics sim)
endif()
set(_targets)
foreach(_name IN LISTS HRP4_BALANCE_EXPORTED)
  set(_target ${_name})
  if(_name STREQUAL "sim")
    set(_target sim_hal)  # hrp4_balance::sim: the simulation backend of the HAL (+ its physics)
  endif()
  list(APPEND _targets ${_target})
  if(_name STREQUAL "balance")
    set(_file hrp4_balance)
  else()
    set(_file hrp4_balance_${_name})
  endif()
  set_target_properties(${_target} PROPERTIES EXPORT_NAME ${_name} OUTPUT_NAME ${_file})
  # The same names in a parent project that add_subdirectory()s this one.
  add_library(hrp4_balance::${_name} ALIAS ${_target})
endforeach()

install(TARGETS ${_targets} EXPORT hrp4_balance_targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Public headers under their folder names (balance/balance_region.hpp, ...). The CAN emulator's
# headers stay out: its library is not exported.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/balance/include/ ${PROJECT_SOURCE_DIR}/hal/include/
                  ${PROJECT_SOURCE_DIR}/wbc/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(TARGET sim_hal)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/sim/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          PATTERN can_emulator EXCLUDE)
endif()

# --- Programs ---------------------------------------------------------------------------------
foreach(_program balance-region hrp4-controller hrp4-joint-emulator)
  if(TARGET ${_program})
    install(TARGETS ${_program} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()

# --- Data: share/hrp4_balance/ ----------------------------------------------------------------
# The robot folders (URDF + RSDF + <name>.robot.xml, hrp4-controller --robot): HRP-4 (ours, the
# default) and JVRC-1 (BSD-2-Clause, models/jvrc1/README.md).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/hrp4 ${PROJECT_SOURCE_DIR}/models/jvrc1
        DESTINATION ${HRP4_BALANCE_DATA_DESTINATION}/models)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/plot-log.py
        DESTINATION ${HRP4_BALANCE_DATA_DESTINATION}/scripts)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/firmware/scenarios/
        DESTINATION ${HRP4_BALANCE_DATA_DESTINATION}/scenarios FILES_MATCHING PATTERN "*.json")
# The build tree's mirror (symbolic links to the sources): programs run from the build tree
# find <build>/share/hrp4_balance as an installed program finds <prefix>/share/hrp4_balance.
set(_mirror ${PROJECT_BINARY_DIR}/share/hrp4_balance)
file(MAKE_DIRECTORY ${_mirror}/models ${_mirror}/scripts)
foreach(_robot hrp4 jvrc1)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/models/${_robot} ${_mirror}/models/${_robot} SYMBOLIC)
endforeach()
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/firmware/scenarios ${_mirror}/scenarios SYMBOLIC)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/scripts/plot-log.py ${_mirror}/scripts/plot-log.py
     SYMBOLIC)

# --- CMake package ----------------------------------------------------------------------------
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/hrp4_balanceConfig.cmake.in
  ${PROJECT_BINARY_DIR}/hrp4_balanceConfig.cmake
  INSTALL_DESTINATION ${HRP4_BALANCE_CMAKE_DESTINATION}
  PATH_VARS HRP4_BALANCE_DATA_DESTINATION)
# 0.x: a minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/hrp4_balanceConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(EXPORT hrp4_balance_targets NAMESPACE hrp4_balance::
        FILE hrp4_balance-targets.cmake DESTINATION ${HRP4_BALANCE_CMAKE_DESTINATION})
install(FILES ${PROJECT_BINARY_DIR}/hrp4_balanceConfig.cmake
              ${PROJECT_BINARY_DIR}/hrp4_balanceConfigVersion.cmake
        DESTINATION ${HRP4_BALANCE_CMAKE_DESTINATION})
# The tinyxml2 finder (wbc_loaders links tinyxml2 privately; static archives
# still need it at the consumer's link).
install(FILES ${PROJECT_SOURCE_DIR}/toolchain/tinyxml2.cmake
        DESTINATION ${HRP4_BALANCE_CMAKE_DESTINATION} RENAME hrp4_balance-tinyxml2.cmake)

# The project's licence (the models carry their own, installed with them).
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})

# --- pkg-config (balance only) ------------------------------------------------------------------
# prefix relative to the .pc file, so that a moved prefix still works.
file(RELATIVE_PATH HRP4_BALANCE_PC_TO_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
string(REGEX REPLACE "/$" "" HRP4_BALANCE_PC_TO_PREFIX "${HRP4_BALANCE_PC_TO_PREFIX}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/hrp4_balance.pc.in
               ${PROJECT_BINARY_DIR}/hrp4_balance.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/hrp4_balance.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# Everything `cmake --install` copies (scripts/test-package.sh builds just this).
set(_installable ${_targets})
foreach(_target balance-region hrp4-controller hrp4-joint-emulator _hrp4_balance)
  if(TARGET ${_target})
    list(APPEND _installable ${_target})
  endif()
endforeach()
add_custom_target(hrp4_balance_installable DEPENDS ${_installable})
