# Hot separation (issue 6): engine and plume plugins, loaded from SS_PLUGIN_DIR with dlopen.
ss_add_test(hotsep_nozzle SOURCES test_nozzle.c TIMEOUT 60)
ss_add_test(hotsep_impingement SOURCES test_impingement.c TIMEOUT 60)
ss_add_test(hotsep_cavity SOURCES test_cavity.c TIMEOUT 60)
