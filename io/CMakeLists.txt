# filtersynth::expression_language -- the scalar expression language of problem files (no YAML).
filtersynth_library(expression_language SOURCES src/scalar_expression.cpp PUBLIC filtersynth::lmi)
# filtersynth::io -- YAML problem files and the result JSON format.
filtersynth_library(io
  SOURCES src/problem_file.cpp src/result_json.cpp src/regions_h2_json.cpp
  PUBLIC filtersynth::theorem1 filtersynth::expression_language nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp)
