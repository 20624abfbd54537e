# filtersynth::filters — runtime estimators (ADFT filter (21), UKF baseline) and the code generator.
add_library(filtersynth_filters src/adft_filter.cpp src/ukf.cpp src/codegen.cpp)
add_library(filtersynth::filters ALIAS filtersynth_filters)
set_target_properties(filtersynth_filters PROPERTIES EXPORT_NAME filters OUTPUT_NAME filtersynth_filters)
target_include_directories(filtersynth_filters PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(filtersynth_filters PUBLIC Eigen3::Eigen filtersynth::synthesis filtersynth_options)
install(TARGETS filtersynth_filters EXPORT filtersynthTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
