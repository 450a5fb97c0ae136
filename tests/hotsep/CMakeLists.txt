# Hot separation (issue 6): engine and plume plugins. The unit tests load the plugins from
# SS_PLUGIN_DIR with dlopen and call their vtables with a fake host (hotsep_common.h); the
# momentum test runs a whole hot separation through the core.
ss_add_test(hotsep_nozzle SOURCES test_nozzle.c TIMEOUT 60)
ss_add_test(hotsep_impingement SOURCES test_impingement.c TIMEOUT 60)
ss_add_test(hotsep_plume_momentum SOURCES test_plume_momentum.c TIMEOUT 60)
ss_add_test(hotsep_cavity SOURCES test_cavity.c TIMEOUT 60)

# Needs the scenario parser and the simulator (left out while the core lacks them).
set(_hs_have_core TRUE)
foreach(pair "scenario/scenario.c|^ssScenario \\*ssLoadScenario\\(" "sim/sim.c|^int ssSimulate\\(")
  string(REPLACE "|" ";" parts "${pair}")
  list(GET parts 0 file)
  list(GET parts 1 regex)
  if(EXISTS ${CMAKE_SOURCE_DIR}/core/src/${file})
    file(STRINGS ${CMAKE_SOURCE_DIR}/core/src/${file} _hit REGEX "${regex}")
    if(NOT _hit)
      set(_hs_have_core FALSE)
    endif()
  else()
    set(_hs_have_core FALSE)
  endif()
endforeach()
if(_hs_have_core)
  ss_add_test(hotsep_momentum SOURCES test_momentum.c TIMEOUT 120)
else()
  message(STATUS "tests/hotsep: ssLoadScenario/ssSimulate not in the core yet: hotsep_momentum left out")
endif()
ss_add_test(hotsep_runlog SOURCES test_runlog.c TIMEOUT 60)
