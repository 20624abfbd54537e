# filtersynth::csdp: the CSDP back-end (CsdpSolver) on Debian's libsdp (CSDP 6.2). libsdp ships
# neither a pkg-config file nor a CMake config; its shared library carries its own LAPACK/BLAS
# dependencies. CSDP's headers need no defines on LP64 (BIT64 only changes index macros this
# back-end does not use on 64-bit sizes), and they stay private to src/.
find_path(CSDP_INCLUDE_DIR csdp/declarations.h REQUIRED)
find_library(CSDP_LIBRARY NAMES sdp REQUIRED)
add_library(filtersynth_csdp src/csdp_solver.cpp src/csdp_interface.cpp)
add_library(filtersynth::csdp ALIAS filtersynth_csdp)
set_target_properties(filtersynth_csdp PROPERTIES EXPORT_NAME csdp OUTPUT_NAME filtersynth_csdp)
target_include_directories(filtersynth_csdp
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CSDP_INCLUDE_DIR})
target_link_libraries(filtersynth_csdp PUBLIC filtersynth::lmi PRIVATE ${CSDP_LIBRARY})
install(TARGETS filtersynth_csdp EXPORT filtersynthTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
