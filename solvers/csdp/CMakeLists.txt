# filtersynth::csdp -- the CSDP back-end (CsdpSolver) on Debian's libsdp (CSDP 6.2, package
# libsdp-dev). libsdp ships neither a pkg-config file nor a CMake config; its shared library
# brings its own LAPACK/BLAS. Its headers need no defines on LP64 (BIT64 only widens the index
# macros) and stay private to src/, as does the library.
find_path(CSDP_INCLUDE_DIR csdp/declarations.h REQUIRED)
find_library(CSDP_LIBRARY NAMES sdp REQUIRED)
filtersynth_library(csdp
  SOURCES src/csdp_solver.cpp src/csdp_interface.cpp
  PUBLIC filtersynth::lmi
  PRIVATE ${CSDP_LIBRARY})
target_include_directories(filtersynth_csdp PRIVATE ${CSDP_INCLUDE_DIR})
