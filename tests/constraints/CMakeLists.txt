# Constraint solver and the guide_pin / latch joints (issue 3).
ss_add_test(constraints_solve SOURCES test_solve.c TIMEOUT 60)
target_include_directories(constraints_solve PRIVATE ${CMAKE_SOURCE_DIR}/plugins/mechanisms/guide_pin)

# A constant load (force at a point, moment) for the end-to-end tests: a test-only plugin,
# built into a folder of its own that the generated test scenarios name in plugin_paths.
add_library(ctest_load MODULE ctest_load.c)
set_target_properties(ctest_load PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/test_plugins)
target_link_libraries(ctest_load PRIVATE stagesep_headers m)

foreach(t guided latch friction latch_after)
  ss_add_test(constraints_${t} SOURCES test_${t}.c e2e_common.c TIMEOUT 120)
  target_include_directories(constraints_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(constraints_${t} PRIVATE SS_CTEST_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  add_dependencies(constraints_${t} ctest_load)
endforeach()

# hinge and ball_joint (issue 15): rigid rotation about the hinge against the closed form,
# release at the angle limit located to 1e-9 s, momentum kept through the release.
ss_add_test(constraints_hinge SOURCES test_hinge.c e2e_common.c TIMEOUT 120)
target_include_directories(constraints_hinge PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(constraints_hinge PRIVATE SS_CTEST_DIR="${CMAKE_CURRENT_BINARY_DIR}")
add_dependencies(constraints_hinge ctest_load)

# Two ball joints on one pair (issue 15): rank-5 rows, the dependent one dropped; the pair
# moves as one body under a force (a = F / (m_a + m_b)), releases at T, then momentum holds.
ss_add_test(constraints_two_ball SOURCES test_two_ball.c e2e_common.c TIMEOUT 120)
target_include_directories(constraints_two_ball PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(constraints_two_ball PRIVATE SS_CTEST_DIR="${CMAKE_CURRENT_BINARY_DIR}")
add_dependencies(constraints_two_ball ctest_load)
