# Finds SLICOT (Debian's libslicot-dev ships the library only: no headers, no CMake or pkg-config
# file). Defines the imported target SLICOT::SLICOT. The shared libslicot.so records its own
# runtime (libgfortran, LAPACK, BLAS) as DT_NEEDED, so nothing else is linked for it.
find_library(SLICOT_LIBRARY NAMES slicot)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SLICOT REQUIRED_VARS SLICOT_LIBRARY)
if(SLICOT_FOUND AND NOT TARGET SLICOT::SLICOT)
  add_library(SLICOT::SLICOT UNKNOWN IMPORTED)
  set_target_properties(SLICOT::SLICOT PROPERTIES IMPORTED_LOCATION "${SLICOT_LIBRARY}")
endif()
mark_as_advanced(SLICOT_LIBRARY)
