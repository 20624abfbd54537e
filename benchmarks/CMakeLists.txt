# Benchmarks: filtersynth against the reference SDP solvers, measured in the same run.
# The reference-solver runners and the random SDPs are the test suite's (tests/support).
add_executable(sdp_benchmark sdp_benchmark.cpp)
target_link_libraries(sdp_benchmark PRIVATE filtersynth::testing_support filtersynth::ipopt_logdet filtersynth::csdp filtersynth::io)

# The generated INS filter against the runtime ADFT filter and the UKF (Google Benchmark).
find_package(benchmark REQUIRED)
add_executable(filter_step_benchmark filter_step_benchmark.cpp)
target_link_libraries(filter_step_benchmark PRIVATE filtersynth_ins_experiment filtersynth::io benchmark::benchmark)
target_include_directories(filter_step_benchmark PRIVATE ${FILTERSYNTH_GENERATED_DIR})
target_compile_definitions(filter_step_benchmark PRIVATE FS_GENERATED_DIR="${FILTERSYNTH_GENERATED_DIR}")
add_dependencies(filter_step_benchmark ins_generated_filter)
