add_executable(lmi_quickstart lmi_quickstart.cpp)
target_link_libraries(lmi_quickstart PRIVATE filtersynth::synthesis)

# The INS alignment experiment (Section 4): the README's main job.
add_library(filtersynth_ins_experiment STATIC ins_alignment/ins_experiment.cpp)
target_include_directories(filtersynth_ins_experiment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/ins_alignment)
target_link_libraries(filtersynth_ins_experiment PUBLIC filtersynth::filters filtersynth::models)
add_executable(ins_alignment ins_alignment/main.cpp)
target_link_libraries(ins_alignment PRIVATE filtersynth_ins_experiment filtersynth_cli_lib)
