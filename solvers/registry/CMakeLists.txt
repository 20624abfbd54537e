# filtersynth::solver_registry: every SdpSolver back-end by name (make_solver, solver_names).
add_library(filtersynth_solver_registry src/registry.cpp)
add_library(filtersynth::solver_registry ALIAS filtersynth_solver_registry)
set_target_properties(filtersynth_solver_registry PROPERTIES EXPORT_NAME solver_registry
  OUTPUT_NAME filtersynth_solver_registry)
target_include_directories(filtersynth_solver_registry
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(filtersynth_solver_registry PUBLIC filtersynth::ipopt_logdet filtersynth::csdp)
install(TARGETS filtersynth_solver_registry EXPORT filtersynthTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
