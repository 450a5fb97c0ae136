ss_add_test(mc_random SOURCES test_random.c TIMEOUT 60)
ss_add_test(mc_stats SOURCES test_stats.c TIMEOUT 60)
ss_add_test(mc_sampling SOURCES test_sampling.c TIMEOUT 60)

# The test plugin that crashes or hangs on chosen samples: a MODULE without the lib prefix,
# in a folder of its own that the test scenario names in plugin_paths (never installed).
add_library(mc_probe MODULE mc_probe.c)
set_target_properties(mc_probe PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/probe_plugins)
target_link_libraries(mc_probe PRIVATE stagesep_headers m)
ss_add_test(mc_campaign SOURCES test_campaign.c TIMEOUT 600)
target_compile_definitions(mc_campaign PRIVATE MC_PROBE_DIR="${CMAKE_CURRENT_BINARY_DIR}/probe_plugins")
add_dependencies(mc_campaign mc_probe)
ss_add_test(mc_sampling_grid SOURCES test_sampling_grid.c TIMEOUT 120)
ss_add_test(mc_envelope_pct SOURCES test_envelope_pct.c TIMEOUT 120)
ss_add_test(mc_clearance_skip SOURCES test_clearance_skip.c TIMEOUT 300)
ss_add_test(mc_envelope_clearance SOURCES test_envelope_clearance.c TIMEOUT 120)
ss_add_test(mc_points SOURCES test_points.c TIMEOUT 120)
target_compile_definitions(mc_points PRIVATE MC_PROBE_DIR="${CMAKE_CURRENT_BINARY_DIR}/probe_plugins")
add_dependencies(mc_points mc_probe)
# Campaigns over MPI ranks (issue 13): mpirun -n 3 --oversubscribe on this machine; skipped
# (exit 77) without MPI.
ss_add_test(mc_mpi SOURCES test_mpi.c TIMEOUT 600)
target_compile_definitions(mc_mpi PRIVATE MC_PROBE_DIR="${CMAKE_CURRENT_BINARY_DIR}/probe_plugins")
if(STAGESEP_HAVE_MPI)
  target_compile_definitions(mc_mpi PRIVATE SS_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
add_dependencies(mc_mpi mc_probe)
# Out of memory while formatting runs.csv rows returns NULL instead of aborting (issue 14):
# every allocation fails in turn through linker-wrapped malloc/realloc.
ss_add_test(mc_row_oom SOURCES test_row_oom.c TIMEOUT 120)
target_link_options(mc_row_oom PRIVATE "LINKER:--wrap=malloc,--wrap=realloc")
add_dependencies(mc_row_oom stagesep_all_plugins)
ss_add_test(mc_messages SOURCES test_messages.c TIMEOUT 120)
ss_add_test(mc_const_scenario SOURCES test_const_scenario.c TIMEOUT 120)
# geometry built once per scenario: runs and a campaign after the STL file is renamed away
ss_add_test(mc_geometry_once SOURCES test_geometry_once.c TIMEOUT 300)
add_dependencies(mc_geometry_once stagesep_all_plugins)
# certified skipping's step rate bound (docs/contact.md): the Bernstein polynomial bound
# against brute-force sampling (~0.1 s), and the step bound against the dense output of real
# runs sampled densely (a few seconds)
ss_add_test(mc_skip_polybound SOURCES test_skip_polybound.c TIMEOUT 60)
ss_add_test(mc_skip_ratebound SOURCES test_skip_ratebound.c TIMEOUT 300)
add_dependencies(mc_skip_ratebound stagesep_all_plugins)
