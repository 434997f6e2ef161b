# Finds tinyxml2 (Debian libtinyxml2-dev) once, as the global target tinyxml2::tinyxml2.
include_guard(GLOBAL)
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
