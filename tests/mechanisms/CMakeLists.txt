# Mechanism and force plugins: unit tests through the ABI (plugins dlopen'ed from the build's
# plugin folder) and end-to-end physics through the core (ssLoadScenario + ssSimulate).
ss_add_test(mechanisms_profiles SOURCES test_profiles.c TIMEOUT 60)

# The end-to-end test needs the scenario parser; until a core source defines ssLoadScenario
# it is left out (instead of breaking the link of the whole test tree).
file(GLOB_RECURSE _ss_scenario_src ${CMAKE_SOURCE_DIR}/core/src/scenario/*.c)
set(_ss_have_parser FALSE)
foreach(f ${_ss_scenario_src})
  file(STRINGS ${f} _hit REGEX "^ssScenario \\*ssLoadScenario\\(")
  if(_hit)
    set(_ss_have_parser TRUE)
  endif()
endforeach()
if(_ss_have_parser)
  ss_add_test(mechanisms_e2e SOURCES test_e2e.c TIMEOUT 120)
else()
  message(STATUS "tests/mechanisms: no ssLoadScenario in core/src/scenario yet: mechanisms_e2e left out")
endif()
