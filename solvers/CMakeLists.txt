# The SDP back-ends, one folder each, all behind filtersynth::lmi's SdpSolver.
add_subdirectory(ipopt_logdet)
add_subdirectory(csdp)      # filtersynth::csdp: CSDP's C library behind SdpSolver
add_subdirectory(registry)  # filtersynth::solver_registry: make_solver(name)
