# The public headers: all a plugin needs.
add_library(stagesep_headers INTERFACE)
target_include_directories(stagesep_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

# The core library: every .c under src/ except the command-line front end.
file(GLOB_RECURSE core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c)
list(FILTER core_sources EXCLUDE REGEX "/src/cli/")
add_library(stagesep_core STATIC ${core_sources})
# GCC 12 at -O3 reports a false stringop-overflow/overread in contact/: it loses track of
# the Tube struct's 3x3 pose through inlined helpers (accessing 72 bytes "in a region of
# size 24"); the accesses are in bounds (ASan-clean in the Debug sanitizer pass).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/contact/contact.c
  ${CMAKE_CURRENT_SOURCE_DIR}/src/contact/tube.c ${CMAKE_CURRENT_SOURCE_DIR}/src/contact/geometry.c PROPERTIES
  COMPILE_OPTIONS "-Wno-stringop-overflow;-Wno-stringop-overread")
# Public: include/stagesep (plugin.h, and stagesep.h for programs that embed the core).
# core/src is private: the tool, and the tests and benchmarks that test internals, ask for
# it by linking stagesep_internal.
target_include_directories(stagesep_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${UDUNITS2_INCLUDE_DIR} ${RANDOM123_INCLUDE_DIR})
target_link_libraries(stagesep_core PUBLIC PkgConfig::FYAML PkgConfig::ODE PkgConfig::CCD ${UDUNITS2_LIBRARY} dl m)
# MPI: only the ranks' file sees mpi.h (the fuzz build compiles the core without MPI)
if(STAGESEP_HAVE_MPI)
  target_link_libraries(stagesep_core PUBLIC MPI::MPI_C)
  set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/src/mc/campaign_ranks.c APPEND PROPERTY
    COMPILE_DEFINITIONS SS_HAVE_MPI=1)
endif()
if(STAGESEP_HAVE_GSL)
  target_link_libraries(stagesep_core PUBLIC GSL::gsl)
  set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/sobol.c APPEND PROPERTY
    COMPILE_DEFINITIONS SS_HAVE_GSL=1)
endif()
target_compile_definitions(stagesep_core PUBLIC
  SS_VERSION="${PROJECT_VERSION}"
  SS_PLUGIN_SUBDIR="${STAGESEP_PLUGIN_SUBDIR}"
  _XOPEN_SOURCE=700 _DEFAULT_SOURCE)

add_library(stagesep_internal INTERFACE)
target_include_directories(stagesep_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(stagesep_internal INTERFACE stagesep_core)

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.c)
add_executable(stagesep ${cli_sources})
target_link_libraries(stagesep PRIVATE stagesep_internal)
install(TARGETS stagesep RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
