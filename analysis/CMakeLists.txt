# filtersynth::analysis -- generic LTI analysis: H-infinity norm, (Q, S, R)-dissipativity on the
# imaginary axis, guaranteed cost, Lipschitz sampling; and the same certificates on SLICOT
# (slicot.hpp: AB13DD, SB03MD, SB02OD), which the project's own routines cross-check in tests.
filtersynth_library(analysis SOURCES src/lti_analysis.cpp src/slicot.cpp
  PUBLIC filtersynth::lmi PRIVATE SLICOT::SLICOT)
