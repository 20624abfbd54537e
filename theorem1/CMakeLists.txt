# filtersynth::theorem1 -- Theorem 1 of the seed paper: the plant (14)-(15) and its augmented
# error system (23), supply rates, LMI (29) (builder and independent evaluation), the design
# (solve + gain recovery) and its certificates.
filtersynth_library(theorem1
  SOURCES src/plant.cpp src/supply_rates.cpp src/lmi29.cpp src/design_options.cpp src/design.cpp
          src/certificates.cpp src/conditioning.cpp src/regions.cpp src/h2.cpp src/observability.cpp
  PUBLIC filtersynth::lmi filtersynth::analysis)
