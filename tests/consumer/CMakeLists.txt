# A project outside the tree that uses installed filtersynth through find_package
# (tests/consumer/run.sh installs the build into a temporary prefix, then builds this).
cmake_minimum_required(VERSION 3.22)
project(filtersynth_consumer LANGUAGES CXX)
find_package(filtersynth 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE filtersynth::synthesis filtersynth::filters filtersynth::models)
