# Aerodynamics (issue 15): the US 1976 atmosphere against the standard's printed table, the
# aero plugin through the ABI (constant coefficients, tables, increments, damping), and NESC
# atmospheric check case 3 (tumbling brick with aerodynamic rate damping) end to end.
ss_add_test(aero_atmosphere SOURCES test_atmosphere.c TIMEOUT 30)
target_include_directories(aero_atmosphere PRIVATE ${CMAKE_SOURCE_DIR}/plugins/forces/aero)
ss_add_test(aero_coefficients SOURCES test_coefficients.c TIMEOUT 30)
target_include_directories(aero_coefficients PRIVATE ${CMAKE_SOURCE_DIR}/tests/mechanisms)
target_link_libraries(aero_coefficients PRIVATE ${CMAKE_DL_LIBS})
ss_add_test(aero_nesc_case3 SOURCES test_nesc_case3.c TIMEOUT 120)
ss_add_test(aero_describe SOURCES test_describe.c TIMEOUT 120)
