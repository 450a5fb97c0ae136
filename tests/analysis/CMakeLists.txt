# The partial-derivative error budget (stagesep sensitivity) against the analytic spring
# separation, and the command's outputs and exit statuses.
ss_add_test(analysis_sensitivity SOURCES test_sensitivity.c TIMEOUT 300)
# Rare failure probabilities (stagesep rare, docs/rare_events.md): the standard normal map
# of the dispersions, the estimators on analytic limit states.
ss_add_test(analysis_rare_map SOURCES test_rare_map.c TIMEOUT 60)
ss_add_test(analysis_rare_estimators SOURCES test_rare_estimators.c TIMEOUT 120)
ss_add_test(analysis_rare_scenario SOURCES test_rare_scenario.c TIMEOUT 600)
# stagesep worstcase: the corner of a monotone analytic response, the first failing sigma
# level against the formula, the exact replay through run --case.
ss_add_test(analysis_worstcase SOURCES test_worstcase.c TIMEOUT 300)
# stagesep sweep: speeds of the analytic spring case at every point of a 1-D and a 2-D sweep,
# units of the range, verdicts, figure scripts, located errors.
ss_add_test(analysis_sweep SOURCES test_sweep.c TIMEOUT 300)
# Sobol' indices: the estimators against the Ishigami function's analytic indices (within
# their bootstrap intervals at N = 10^4) and mc --sampling sobol's files.
ss_add_test(analysis_sobol SOURCES test_sobol.c TIMEOUT 300)
# stagesep screen: rank regression and rank-sum statistics on a made-up campaign with a known
# answer.
ss_add_test(analysis_screen SOURCES test_screen.c TIMEOUT 120)
# The shared option parser of the analysis commands (cli/anaopts.c): the same refusals, exit
# statuses and usage in each of them.
ss_add_test(analysis_options SOURCES test_options.c TIMEOUT 60)
# The analyses out of memory: an error and a diagnostic, never abort() and never a silently
# different result (each of their allocations outside the runs fails in turn through
# linker-wrapped calloc; the per-run functions are wrapped to leave the runs' own alone).
ss_add_test(analysis_oom SOURCES test_oom.c TIMEOUT 120)
target_link_options(analysis_oom PRIVATE "LINKER:--wrap=calloc" "LINKER:--wrap=ssMc_RunAtValues"
                    "LINKER:--wrap=ssMc_RunText")
add_dependencies(analysis_oom stagesep_all_plugins)
