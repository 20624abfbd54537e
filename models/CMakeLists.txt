# filtersynth::models -- WGS-84 Earth, the INS error model, the strapdown INS simulator.
filtersynth_library(models SOURCES src/earth.cpp src/ins_error_model.cpp src/ins_simulator.cpp
  PUBLIC filtersynth::theorem1)
