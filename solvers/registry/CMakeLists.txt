# filtersynth::solver_registry -- every SdpSolver back-end by name (make_solver, solver_names),
# for the command line and the shared conformance tests.
filtersynth_library(solver_registry
  SOURCES src/registry.cpp
  PUBLIC filtersynth::ipopt_logdet filtersynth::csdp)
