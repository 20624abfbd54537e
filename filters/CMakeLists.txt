# filtersynth::filters -- runtime estimators: the ADFT filter (21) and the UKF baseline.
filtersynth_library(filters SOURCES src/adft_filter.cpp src/ukf.cpp PUBLIC filtersynth::theorem1)
