# Benchmarks: filtersynth against the reference SDP solvers, measured in the same run.
add_library(filtersynth_bench_support STATIC thm1_shaped.cpp ${PROJECT_SOURCE_DIR}/tests/support/reference_solvers.cpp)
target_include_directories(filtersynth_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(filtersynth_bench_support PUBLIC filtersynth::synthesis)
add_executable(sdp_benchmark sdp_benchmark.cpp)
target_link_libraries(sdp_benchmark PRIVATE filtersynth_bench_support)
