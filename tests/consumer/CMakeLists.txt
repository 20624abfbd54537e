# A project outside the tree that uses installed filtersynth through find_package
# (tests/consumer/run.sh installs the build into a temporary prefix, then builds and runs this).
cmake_minimum_required(VERSION 3.22)
project(filtersynth_consumer LANGUAGES CXX)
find_package(filtersynth 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE filtersynth::synthesis filtersynth::filters filtersynth::models)
# The README's API example, built against the installed package: it checks the H-infinity norm it
# computes against the closed form and exits 1 when they differ.
add_executable(quickstart ${CMAKE_CURRENT_SOURCE_DIR}/../../examples/lmi_quickstart.cpp)
target_link_libraries(quickstart PRIVATE filtersynth::synthesis)
