# filtersynth::search -- NLopt search over alpha and lambda for the best Theorem-1 design.
filtersynth_library(search SOURCES src/search.cpp PUBLIC filtersynth::theorem1 PRIVATE NLopt::nlopt)
