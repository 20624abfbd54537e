add_executable(lmi_quickstart lmi_quickstart.cpp)
target_link_libraries(lmi_quickstart PRIVATE filtersynth::ipopt_logdet)

# The INS alignment experiment (Section 4): the README's main job.
add_library(filtersynth_ins_experiment STATIC ins_alignment/ins_experiment.cpp ins_alignment/fault_limit.cpp)
target_include_directories(filtersynth_ins_experiment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/ins_alignment)
target_link_libraries(filtersynth_ins_experiment PUBLIC filtersynth::filters filtersynth::models filtersynth::io)
add_executable(ins_alignment ins_alignment/main.cpp)
target_compile_definitions(ins_alignment PRIVATE
  FILTERSYNTH_INS_PROBLEM="${CMAKE_CURRENT_SOURCE_DIR}/ins_alignment/tuned.yaml")
target_link_libraries(ins_alignment PRIVATE filtersynth_ins_experiment filtersynth_cli_lib)

# A measurement CSV from the INS simulator, for the deployment example.
add_executable(ins_simulate ins_alignment/simulate.cpp)
target_link_libraries(ins_simulate PRIVATE filtersynth_ins_experiment CLI11::CLI11)

# The deployment example: the INS filter is synthesised from paper.yaml and generated as a header
# at build time by the real command line (synth, then codegen), and used by a program that includes
# only that header. The header is also what tests/ and benchmarks/ compare with the runtime filter.
set(FILTERSYNTH_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated CACHE INTERNAL "Generated filters")
set(gen ${FILTERSYNTH_GENERATED_DIR})
set(ins_yaml ${CMAKE_CURRENT_SOURCE_DIR}/ins_alignment/paper.yaml)
add_custom_command(OUTPUT ${gen}/ins_result.json
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}
  COMMAND filtersynth synth ${ins_yaml} --json ${gen}/ins_result.json
  DEPENDS filtersynth ${ins_yaml}
  COMMENT "Theorem 1 for the INS problem (paper.yaml)" VERBATIM)
add_custom_command(OUTPUT ${gen}/nav/InsAdftFilter.hpp
  COMMAND filtersynth codegen ${gen}/ins_result.json --class InsAdftFilter --namespace nav --out ${gen}/nav
  DEPENDS filtersynth ${gen}/ins_result.json
  COMMENT "Generating nav::InsAdftFilter" VERBATIM)
add_custom_target(ins_generated_filter DEPENDS ${gen}/nav/InsAdftFilter.hpp)

add_executable(deploy deploy/main.cpp)
add_dependencies(deploy ins_generated_filter)
target_include_directories(deploy PRIVATE ${gen})
set_target_properties(deploy PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(deploy PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Werror)
if(FILTERSYNTH_SANITIZE)
  target_compile_options(deploy PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(deploy PRIVATE -fsanitize=address,undefined)
endif()
