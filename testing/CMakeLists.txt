# filtersynth::testing_support -- what tests and benchmarks share: the SDP example set with
# closed-form answers, the independent reference solvers (CSDP, SDPA, DSDP binaries), the small
# test plant and the random Theorem-1-shaped plants.
filtersynth_library(testing_support NO_INSTALL
  SOURCES src/sdp_examples.cpp src/reference_solvers.cpp src/thm1_shaped.cpp
  PUBLIC filtersynth::lmi filtersynth::theorem1)
