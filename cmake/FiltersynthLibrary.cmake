# filtersynth_library(NAME SOURCES src... [PUBLIC libs...] [PRIVATE libs...] [NO_INSTALL])
# One library per job: target filtersynth_NAME, alias filtersynth::NAME, public headers in
# <folder>/include (installed), sources private to the folder.
function(filtersynth_library name)
  cmake_parse_arguments(L "NO_INSTALL" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(filtersynth_${name} ${L_SOURCES})
  add_library(filtersynth::${name} ALIAS filtersynth_${name})
  set_target_properties(filtersynth_${name} PROPERTIES EXPORT_NAME ${name}
                                                      OUTPUT_NAME filtersynth_${name})
  target_include_directories(filtersynth_${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(filtersynth_${name} PUBLIC filtersynth_options ${L_PUBLIC}
                                            PRIVATE ${L_PRIVATE})
  if(NOT L_NO_INSTALL)
    install(TARGETS filtersynth_${name} EXPORT filtersynthTargets)
    install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endfunction()
