# filtersynth::analysis -- generic LTI analysis: H-infinity norm, (Q, S, R)-dissipativity on the
# imaginary axis, guaranteed cost, Lipschitz sampling.
filtersynth_library(analysis SOURCES src/lti_analysis.cpp PUBLIC filtersynth::lmi)
