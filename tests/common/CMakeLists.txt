# The shared test helpers themselves (sstest.h, sstmp.h).
ss_add_test(common_tmpdir SOURCES test_tmpdir.c TIMEOUT 30)
