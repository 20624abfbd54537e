# filtersynth::synthesis — LMI builder, canonical SDP form, solver back-ends, SDPA I/O.
find_package(OpenMP REQUIRED)
add_library(filtersynth_synthesis
  src/expression.cpp
  src/program.cpp
  src/sdp.cpp
  src/solver.cpp
  src/sdpa.cpp
  src/theorem1.cpp
  src/plant.cpp
  src/certificates.cpp
  src/design.cpp
  src/problem_file.cpp
  src/search.cpp
  src/ipopt_logdet_solver.cpp
  src/internal/barrier.cpp
  src/internal/primal_dual.cpp
  src/internal/scaling.cpp
  src/internal/ipopt_centering.cpp)
add_library(filtersynth::synthesis ALIAS filtersynth_synthesis)
set_target_properties(filtersynth_synthesis PROPERTIES EXPORT_NAME synthesis OUTPUT_NAME filtersynth_synthesis)
target_include_directories(filtersynth_synthesis
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(filtersynth_synthesis
  PUBLIC Eigen3::Eigen filtersynth_options
  PRIVATE PkgConfig::IPOPT CHOLMOD::CHOLMOD OpenMP::OpenMP_CXX yaml-cpp NLopt::nlopt)
# Eigen's own OpenMP GEMM splits even 60 x 60 products across threads; on the 2-core CI machine
# the team start-up and spin-waits made random_sdp_200_60 2.5x slower than one thread. Threads
# stay where the work is large (the Hessian loop of barrier.cpp).
target_compile_definitions(filtersynth_synthesis PRIVATE EIGEN_DONT_PARALLELIZE)
install(TARGETS filtersynth_synthesis EXPORT filtersynthTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
