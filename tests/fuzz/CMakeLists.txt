# libFuzzer targets for the input readers (issue 13), built as a project of their own with clang:
#   cmake -S tests/fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14   (scripts/fuzz.sh does this)
# Only the libraries the readers need are compiled (lmi, analysis, theorem1, the expression
# language and io: no solver back-end, no Ipopt), all with -fsanitize=fuzzer-no-link,address,
# undefined so that libFuzzer sees their coverage.
cmake_minimum_required(VERSION 3.22)
project(filtersynth_fuzz LANGUAGES CXX)

get_filename_component(root "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
list(APPEND CMAKE_MODULE_PATH "${root}/cmake")
include(GNUInstallDirs)
include(FiltersynthLibrary)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(SLICOT REQUIRED)  # analysis/ computes certificates with SLICOT (cmake/FindSLICOT.cmake)

set(sanitizers -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
add_library(filtersynth_options INTERFACE)
target_compile_features(filtersynth_options INTERFACE cxx_std_20)
target_compile_options(filtersynth_options INTERFACE ${sanitizers} -fno-omit-frame-pointer -g -O1)
target_link_options(filtersynth_options INTERFACE -fsanitize=address,undefined)

add_subdirectory(${root}/lmi lmi)
add_subdirectory(${root}/analysis analysis)
add_subdirectory(${root}/theorem1 theorem1)
add_subdirectory(${root}/io io)

# One executable per reader; the name is the folder of its seed corpus (tests/fuzz/NAME/corpus).
function(fuzz_target name)
  add_executable(${name}_fuzzer ${name}_fuzzer.cpp)
  target_link_libraries(${name}_fuzzer PRIVATE ${ARGN} filtersynth_options)
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
endfunction()
fuzz_target(sdpa filtersynth::lmi)
fuzz_target(expression filtersynth::expression_language)
fuzz_target(problem_yaml filtersynth::io)
fuzz_target(result_json filtersynth::io)
fuzz_target(deploy_csv)
target_include_directories(deploy_csv_fuzzer PRIVATE ${root}/examples/deploy)
