# Physics verification of the core: torque-free motion (analytic and NESC check case 2),
# time-varying inertia, breakpoints, event location, determinism, the diagonal-inertia path
# against the general one.
set(testkit_dir ${CMAKE_CURRENT_BINARY_DIR}/testkit_plugins)
add_library(testkit MODULE testkit/testkit.c)
set_target_properties(testkit PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${testkit_dir} C_VISIBILITY_PRESET hidden)
target_link_libraries(testkit PRIVATE stagesep_headers m)

foreach(t torque_free nesc_case2 breakpoints_events mass_rate determinism diagonal_inertia)
  ss_add_test(physics_${t} SOURCES ${t}.c)
  target_compile_definitions(physics_${t} PRIVATE SS_TESTKIT_DIR="${testkit_dir}")
  add_dependencies(physics_${t} testkit)
endforeach()
