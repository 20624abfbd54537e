find_package(GTest REQUIRED)
include(GoogleTest)


# One executable per area keeps translation units small and lets ctest run them in parallel.
function(filtersynth_test name)
  cmake_parse_arguments(T "SLOW" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE filtersynth::testing_support filtersynth::ipopt_logdet
    filtersynth::io filtersynth::search GTest::gmock GTest::gtest_main ${T_LIBS})
  if(T_SLOW)
    gtest_discover_tests(${name} PROPERTIES LABELS slow DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

filtersynth_test(expression_test)
filtersynth_test(program_test)
filtersynth_test(solver_test LIBS filtersynth::solver_registry)
filtersynth_test(csdp_solver_test LIBS filtersynth::csdp)
filtersynth_test(sdpa_test)
filtersynth_test(barrier_test)
target_include_directories(barrier_test PRIVATE ${PROJECT_SOURCE_DIR}/solvers/ipopt_logdet/src)
target_link_libraries(barrier_test PRIVATE CHOLMOD::CHOLMOD)
filtersynth_test(reference_solvers_test SLOW LIBS filtersynth::csdp)
filtersynth_test(cli_test LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE FILTERSYNTH_CLI_PATH="$<TARGET_FILE:filtersynth>")
add_dependencies(cli_test filtersynth)
# Sweeps: local vs `mpirun -np 3` (when MPI is found), SIGKILL + --resume, failing points, families.
# Slow (about a minute in Release, runs mpirun and SIGKILLs whole jobs): the Release pass runs
# it; under the sanitizers OpenMPI's own allocations would read as leaks.
filtersynth_test(sweep_test SLOW LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(sweep_test PRIVATE FILTERSYNTH_CLI_PATH="$<TARGET_FILE:filtersynth>"
  FS_SWEEP_DATA="${CMAKE_CURRENT_SOURCE_DIR}/sweep" FS_MPIEXEC="$<$<BOOL:${MPI_C_FOUND}>:${MPIEXEC_EXECUTABLE}>")
add_dependencies(sweep_test filtersynth)
filtersynth_test(models_test LIBS filtersynth::models)
filtersynth_test(theorem1_test)
filtersynth_test(farkas_test)
filtersynth_test(presolve_test LIBS filtersynth::csdp)
filtersynth_test(regions_h2_test LIBS filtersynth::models)
filtersynth_test(certificates_test)
filtersynth_test(slicot_test)
filtersynth_test(design_test LIBS filtersynth::models filtersynth::csdp)
filtersynth_test(conditioning_test)
filtersynth_test(ins_test LIBS filtersynth_ins_experiment)
filtersynth_test(ins_design_test SLOW LIBS filtersynth_ins_experiment)
filtersynth_test(search_test SLOW)
filtersynth_test(problem_file_test LIBS filtersynth::models filtersynth::csdp)
target_compile_definitions(problem_file_test PRIVATE FILTERSYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
filtersynth_test(ins_infeasible_test SLOW)
target_compile_definitions(ins_infeasible_test PRIVATE FILTERSYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# ---------- Generated filters (issue #5). The INS header comes from examples/ (synth + codegen of
# paper.yaml); three random plants are written by make_random_problem, synthesised and generated
# here by the real command line. Each header is compiled in its own translation unit with the
# strict flags below, in float and in double, and run back to back with the runtime filter.
set(gen ${FILTERSYNTH_GENERATED_DIR})
add_executable(make_random_problem codegen/make_random_problem.cpp)
set(random_headers)
foreach(pair "random1;1" "random2;5" "random3;6")
  list(GET pair 0 name)
  list(GET pair 1 seed)
  add_custom_command(OUTPUT ${gen}/${name}.yaml
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}/gen
    COMMAND make_random_problem ${seed} ${gen}/${name}.yaml
    DEPENDS make_random_problem VERBATIM)
  add_custom_command(OUTPUT ${gen}/${name}.json
    COMMAND filtersynth synth ${gen}/${name}.yaml --json ${gen}/${name}.json
    DEPENDS filtersynth ${gen}/${name}.yaml COMMENT "Theorem 1 for the random plant ${name} (seed ${seed})" VERBATIM)
  add_custom_command(OUTPUT ${gen}/gen/${name}_filter.hpp
    COMMAND filtersynth codegen ${gen}/${name}.json --class ${name}_filter --namespace gen::random --out ${gen}/gen
    DEPENDS filtersynth ${gen}/${name}.json VERBATIM)
  list(APPEND random_headers ${gen}/gen/${name}_filter.hpp)
endforeach()
add_custom_target(random_generated_filters DEPENDS ${random_headers})

set(strict_flags -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Werror)
add_library(codegen_harnesses OBJECT)
foreach(name ins random1 random2 random3)
  if(name STREQUAL "ins")
    set(header nav/InsAdftFilter.hpp)
    set(cls nav::InsAdftFilter)
  else()
    set(header gen/${name}_filter.hpp)
    set(cls gen::random::${name}_filter)
  endif()
  foreach(scalar double float)
    set(src ${CMAKE_CURRENT_BINARY_DIR}/harness_${name}_${scalar}.cpp)
    # One copy of the harness per class and Scalar: the defines differ, the source is the same.
    configure_file(codegen/strict_harness.cpp ${src} COPYONLY)
    target_sources(codegen_harnesses PRIVATE ${src})
    set(defs "FS_HEADER=\"${header}\"" "FS_CLASS=${cls}" "FS_SCALAR=${scalar}" "FS_ENTRY=${name}_${scalar}"
             "FS_NAME=\"${name}<${scalar}>\"")
    if(name STREQUAL "ins")
      list(APPEND defs FS_INS_LABELS)
    endif()
    set_source_files_properties(${src} PROPERTIES COMPILE_DEFINITIONS "${defs}"
      OBJECT_DEPENDS "${gen}/${header}")
  endforeach()
endforeach()
target_include_directories(codegen_harnesses PRIVATE ${gen} ${CMAKE_CURRENT_SOURCE_DIR}/codegen)
set_target_properties(codegen_harnesses PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(codegen_harnesses PRIVATE ${strict_flags})
if(FILTERSYNTH_SANITIZE)
  target_compile_options(codegen_harnesses PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
endif()
add_dependencies(codegen_harnesses ins_generated_filter random_generated_filters)

# The digest is taken at configure time; re-configure when the file changes, or the test would
# compare the new header with the old digest.
file(SHA256 ${PROJECT_SOURCE_DIR}/examples/ins_alignment/paper.yaml paper_yaml_sha256)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/examples/ins_alignment/paper.yaml)
filtersynth_test(codegen_test LIBS codegen_harnesses filtersynth_ins_experiment filtersynth_cli_lib)
target_include_directories(codegen_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/codegen)
target_compile_definitions(codegen_test PRIVATE
  FS_GENERATED_DIR="${gen}" FS_CLI_PATH="$<TARGET_FILE:filtersynth>"
  FS_INS_SIMULATE="$<TARGET_FILE:ins_simulate>" FS_DEPLOY="$<TARGET_FILE:deploy>"
  FS_PAPER_SHA256="${paper_yaml_sha256}")
add_dependencies(codegen_test filtersynth ins_simulate deploy)

# Zero allocations during step(): global operator new (and, outside the sanitizer build, malloc)
# replaced by counting versions, in an executable of its own.
filtersynth_test(codegen_alloc_test LIBS codegen_harnesses filtersynth_ins_experiment)
target_sources(codegen_alloc_test PRIVATE codegen/allocation_counter.cpp)
target_include_directories(codegen_alloc_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/codegen)
target_compile_definitions(codegen_alloc_test PRIVATE FS_GENERATED_DIR="${gen}")

# The installed package: `cmake --install` into a temporary prefix, then an outside project
# (tests/consumer) built with find_package(filtersynth) checks closed forms through it.
filtersynth_test(hostile_input_test LIBS filtersynth_cli_lib)
target_compile_definitions(hostile_input_test PRIVATE FS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
filtersynth_test(child_pool_test LIBS filtersynth_cli_lib)

# The bad-input corpus (tests/bad_inputs, issue 13): every case exits 2 with one line naming the
# input and writes nothing. Release build only ("slow": the sanitizer pass skips it).
if(TARGET deploy)
  set(bad_inputs_deploy $<TARGET_FILE:deploy>)
else()
  set(bad_inputs_deploy -)
endif()
add_test(NAME BadInputs.EveryCaseExits2WithOneLineAndWritesNothing
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/run.sh $<TARGET_FILE:filtersynth>
          ${bad_inputs_deploy} ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs)
set_tests_properties(BadInputs.EveryCaseExits2WithOneLineAndWritesNothing PROPERTIES
  LABELS "slow;bad_inputs" TIMEOUT 1800)

add_test(NAME InstalledPackage.FindPackageConsumerBuildsAndRuns
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/consumer
          ${CMAKE_CURRENT_BINARY_DIR}/consumer_work)
set_tests_properties(InstalledPackage.FindPackageConsumerBuildsAndRuns PROPERTIES LABELS slow TIMEOUT 900)

# scripts/check_ins_criteria.py (issue 12 item 4): verdicts on hand-made tables.json contents.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME InsCriteriaScript.VerdictsOnHandMadeTables
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_ins_criteria_test.py
                   ${PROJECT_SOURCE_DIR}/scripts/check_ins_criteria.py)
endif()
