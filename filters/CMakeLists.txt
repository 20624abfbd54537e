# filtersynth::filters — runtime estimators and the code generator.
add_library(filtersynth_filters INTERFACE)
add_library(filtersynth::filters ALIAS filtersynth_filters)
set_target_properties(filtersynth_filters PROPERTIES EXPORT_NAME filters)
target_include_directories(filtersynth_filters INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(filtersynth_filters INTERFACE Eigen3::Eigen filtersynth_options)
install(TARGETS filtersynth_filters EXPORT filtersynthTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
