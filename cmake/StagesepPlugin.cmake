# stagesep_add_plugin(NAME SOURCES src.c ... [INCLUDE_DIRS ...] [LIBRARIES ...])
# Builds a stagesep plugin: a MODULE library named NAME.so (no "lib" prefix), compiled
# against the public headers only (plugins never link the core), hidden visibility so that
# only the entry symbol is exported. In the source tree it lands in the build's plugin
# folder and installs with the tool; out of tree it goes to the caller's build folder.
function(stagesep_add_plugin name)
  cmake_parse_arguments(P "" "" "SOURCES;INCLUDE_DIRS;LIBRARIES" ${ARGN})
  add_library(${name} MODULE ${P_SOURCES})
  set_target_properties(${name} PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden
                        C_STANDARD 11 C_STANDARD_REQUIRED ON)
  if(TARGET stagesep::headers)
    target_link_libraries(${name} PRIVATE stagesep::headers)
  elseif(TARGET stagesep_headers)
    target_link_libraries(${name} PRIVATE stagesep_headers)
  endif()
  if(P_INCLUDE_DIRS)
    target_include_directories(${name} PRIVATE ${P_INCLUDE_DIRS})
  endif()
  target_link_libraries(${name} PRIVATE m ${P_LIBRARIES})
  if(DEFINED STAGESEP_BUILD_PLUGIN_DIR)
    set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${STAGESEP_BUILD_PLUGIN_DIR})
    install(TARGETS ${name} LIBRARY DESTINATION ${STAGESEP_PLUGIN_SUBDIR})
    set_property(GLOBAL APPEND PROPERTY STAGESEP_PLUGIN_TARGETS ${name})
  endif()
endfunction()

