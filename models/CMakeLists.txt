# filtersynth::models — plant models and simulators (the stationary-base INS).
add_library(filtersynth_models src/earth.cpp src/ins_error_model.cpp src/ins_simulator.cpp)
add_library(filtersynth::models ALIAS filtersynth_models)
set_target_properties(filtersynth_models PROPERTIES EXPORT_NAME models)
target_include_directories(filtersynth_models PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(filtersynth_models PUBLIC Eigen3::Eigen filtersynth::synthesis filtersynth_options)
install(TARGETS filtersynth_models EXPORT filtersynthTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
