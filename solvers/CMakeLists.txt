# The SDP back-ends, one folder each, all behind filtersynth::lmi's SdpSolver.
add_subdirectory(ipopt_logdet)
