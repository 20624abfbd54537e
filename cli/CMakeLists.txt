# The `filtersynth` command-line tool.
add_library(filtersynth_cli_lib STATIC atomic_file.cpp exit_status.cpp sdp_command.cpp synth_command.cpp sweep_command.cpp gnuplot.cpp codegen_command.cpp)
target_sources(filtersynth_cli_lib PRIVATE option_checks.cpp)
target_sources(filtersynth_cli_lib PRIVATE solver_option.cpp)
target_sources(filtersynth_cli_lib PRIVATE sweep_plan.cpp sweep_journal.cpp sweep_point_runner.cpp sweep_output.cpp
  sweep_family.cpp sweep_session.cpp $<IF:$<BOOL:${MPI_C_FOUND}>,sweep_mpi.cpp,sweep_mpi_none.cpp>)
if(MPI_C_FOUND)
  target_link_libraries(filtersynth_cli_lib PRIVATE MPI::MPI_C)
endif()
target_include_directories(filtersynth_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(filtersynth_cli_lib PUBLIC filtersynth::io filtersynth::search filtersynth::solver_registry filtersynth::codegen
  nlohmann_json::nlohmann_json CLI11::CLI11 yaml-cpp)
target_compile_definitions(filtersynth_cli_lib PRIVATE FILTERSYNTH_VERSION="${PROJECT_VERSION}")
add_executable(filtersynth main.cpp)
target_link_libraries(filtersynth PRIVATE filtersynth_cli_lib)
install(TARGETS filtersynth)
