ss_add_test(mc_random SOURCES test_random.c TIMEOUT 60)
ss_add_test(mc_stats SOURCES test_stats.c TIMEOUT 60)
ss_add_test(mc_sampling SOURCES test_sampling.c TIMEOUT 60)
