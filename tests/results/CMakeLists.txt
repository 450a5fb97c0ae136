# Results an engineer reads (issue 10): coning applicability, interface gap, derived
# quantities, requirement margins, campaign percentiles and the replay of failing runs.
ss_add_test(results_coning SOURCES test_coning.c TIMEOUT 120)
ss_add_test(results_quantities SOURCES test_quantities.c TIMEOUT 120)
ss_add_test(results_campaign SOURCES test_campaign.c TIMEOUT 300)
ss_add_test(results_pairs SOURCES test_pairs.c TIMEOUT 120)
ss_add_test(results_columns SOURCES test_columns.c TIMEOUT 120)
ss_add_test(results_history_clearance SOURCES test_history_clearance.c TIMEOUT 120)
