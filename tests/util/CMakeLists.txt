# The core's small utilities (issue 14: one growing array).
ss_add_test(util_grow SOURCES test_grow.c TIMEOUT 30)
# a failing allocation on demand: realloc is wrapped (the test's __wrap_realloc)
target_link_options(util_grow PRIVATE "LINKER:--wrap=realloc")
