cmake_minimum_required(VERSION 3.22)
project(filtersynth VERSION 0.1.0 LANGUAGES CXX)

option(FILTERSYNTH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FILTERSYNTH_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(FILTERSYNTH_BUILD_EXAMPLES "Build the examples" ON)
option(FILTERSYNTH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FILTERSYNTH_WITH_MPI "Build `sweep --mpi` when MPI is found" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(FiltersynthLibrary)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(CHOLMOD REQUIRED)
find_package(SLICOT REQUIRED)  # the certificates' reference library (analysis/src/slicot.cpp)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(NLopt REQUIRED)
if(FILTERSYNTH_WITH_MPI)  # optional: `sweep --mpi` (cli/sweep_mpi.cpp); FindMPI's C part needs C
  include(CheckLanguage)
  check_language(C)
  if(CMAKE_C_COMPILER)
    enable_language(C)
    find_package(MPI COMPONENTS C)
  endif()
endif()

# Project-wide compile settings live on an interface target, never in global flags.
add_library(filtersynth_options INTERFACE)
target_compile_features(filtersynth_options INTERFACE cxx_std_20)
target_compile_options(filtersynth_options INTERFACE
  $<BUILD_INTERFACE:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>
  # GCC 12 warns falsely on std::string copies at -O2 (GCC bug 105329).
  $<BUILD_INTERFACE:$<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>>)
if(FILTERSYNTH_SANITIZE)
  target_compile_options(filtersynth_options INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(filtersynth_options INTERFACE -fsanitize=address,undefined)
endif()
install(TARGETS filtersynth_options EXPORT filtersynthTargets)

# One library per job (README, "Layout"); each folder's CMakeLists.txt says what it links.
add_subdirectory(lmi)        # filtersynth::lmi: LMI builder, canonical SDP, SDPA I/O, SdpSolver
add_subdirectory(solvers)    # filtersynth::ipopt_logdet, ...: the back-ends
add_subdirectory(analysis)   # filtersynth::analysis: generic LTI analysis
add_subdirectory(theorem1)   # filtersynth::theorem1: plant, supply rates, LMI (29), design
add_subdirectory(search)     # filtersynth::search: NLopt search over alpha, lambda
add_subdirectory(io)         # filtersynth::io: problem files, result JSON; expression language
add_subdirectory(filters)    # filtersynth::filters: runtime ADFT filter, UKF
add_subdirectory(codegen)    # filtersynth::codegen: filters as self-contained C++ classes
add_subdirectory(models)     # filtersynth::models: Earth, INS error model, INS simulator
add_subdirectory(cli)        # the filtersynth command
if(FILTERSYNTH_BUILD_TESTS OR FILTERSYNTH_BUILD_BENCHMARKS)
  add_subdirectory(testing)  # filtersynth::testing_support: shared by tests and benchmarks
endif()

if(FILTERSYNTH_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(FILTERSYNTH_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(FILTERSYNTH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/filtersynthConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/filtersynthConfig.cmake"
  INSTALL_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/filtersynth")
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/filtersynthConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(EXPORT filtersynthTargets NAMESPACE filtersynth::
  DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/filtersynth")
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/filtersynthConfig.cmake"
  "${CMAKE_CURRENT_BINARY_DIR}/filtersynthConfigVersion.cmake" cmake/FindCHOLMOD.cmake cmake/FindSLICOT.cmake
  cmake/FiltersynthLibrary.cmake
  DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/filtersynth")
