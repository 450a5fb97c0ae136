# Scenario parser, units, validate and schema commands.
#
# Test plugins of this folder go to <build>/tests/scenario/plugins, not to the build's
# plugin folder: they are not installed and do not appear in the generated schema. The test
# scenarios name that folder in plugin_paths.
foreach(kind mech force)
  add_library(sstest_${kind} MODULE sstest_plugin.c)
  set_target_properties(sstest_${kind} PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/plugins)
  target_link_libraries(sstest_${kind} PRIVATE stagesep_headers m)
endforeach()
target_compile_definitions(sstest_force PRIVATE SSTEST_FORCE)

ss_add_test(scenario_units SOURCES test_units.c TIMEOUT 30)
ss_add_test(scenario_parse SOURCES test_parse.c TIMEOUT 60)
add_dependencies(scenario_parse sstest_mech sstest_force)
ss_add_test(scenario_schema SOURCES test_schema.c TIMEOUT 30)
ss_add_test(scenario_schema_examples SOURCES test_schema_examples.c TIMEOUT 60)
# Hostile input (issue 16). The TIMEOUT is part of the test: the hang input and the formerly
# quadratic inputs (72 s, 115 s before) must be judged well inside it.
ss_add_test(scenario_input SOURCES test_input.c TIMEOUT 60)
ss_add_test(scenario_oom SOURCES test_oom.c TIMEOUT 60)
ss_add_test(scenario_frames_output SOURCES test_frames_output.c TIMEOUT 120)
ss_add_test(scenario_schema_plugins SOURCES test_schema_plugins.c TIMEOUT 60)
add_dependencies(scenario_schema_plugins sstest_mech sstest_force)
ss_add_test(scenario_validate_setup SOURCES test_validate_setup.c TIMEOUT 120)
# The key tables of the core's sections against the parser (issue 14).
ss_add_test(scenario_keys SOURCES test_keys.c TIMEOUT 60)
add_dependencies(scenario_keys sstest_mech sstest_force)
