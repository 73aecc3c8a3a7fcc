# Finds OpenGL ES 3 (headers GLES3/gl3.h, library GLESv2 from glvnd or Mesa) and defines GLES3::GLES3.
# CMake 3.25's FindOpenGL has no GLES component yet, hence this small module.
find_path(GLES3_INCLUDE_DIR GLES3/gl3.h)
find_library(GLES3_LIBRARY NAMES GLESv2)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(GLES3 REQUIRED_VARS GLES3_LIBRARY GLES3_INCLUDE_DIR)
if(GLES3_FOUND AND NOT TARGET GLES3::GLES3)
  add_library(GLES3::GLES3 UNKNOWN IMPORTED)
  set_target_properties(GLES3::GLES3 PROPERTIES
    IMPORTED_LOCATION "${GLES3_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${GLES3_INCLUDE_DIR}")
endif()
mark_as_advanced(GLES3_INCLUDE_DIR GLES3_LIBRARY)
