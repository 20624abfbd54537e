# filtersynth::lmi -- the LMI/SDP modelling layer: expressions, programs, the canonical SDP form,
# SDPA I/O and the SdpSolver interface every back-end implements. Needs only Eigen.
filtersynth_library(lmi
  SOURCES src/expression.cpp src/program.cpp src/sdp.cpp src/sdpa.cpp src/solver.cpp src/steer.cpp src/jacobi.cpp
          src/input_limits.cpp
          src/presolve.cpp src/farkas.cpp
  PUBLIC Eigen3::Eigen)
