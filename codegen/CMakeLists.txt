# filtersynth::codegen -- synthesised filters as self-contained C++17 classes (docs/codegen.md).
filtersynth_library(codegen SOURCES src/codegen.cpp
  PUBLIC filtersynth::filters filtersynth::expression_language)
