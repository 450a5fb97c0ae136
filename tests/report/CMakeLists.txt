# Figures, report.md and compare (issue 7).
find_package(ZLIB)
ss_add_test(report_plot SOURCES test_plot.c pngcheck.c TIMEOUT 300)
if(ZLIB_FOUND)
  # decodes the PNGs to check that each figure shows data (without zlib: signature and size only)
  target_link_libraries(report_plot PRIVATE ZLIB::ZLIB)
  target_compile_definitions(report_plot PRIVATE SS_HAVE_ZLIB=1)
endif()
ss_add_test(report_compare SOURCES test_compare.c TIMEOUT 600)
ss_add_test(report_decimate SOURCES test_decimate.c)
ss_add_test(report_csvfields SOURCES test_csvfields.c TIMEOUT 30)
# The core's malloc/calloc/realloc go through the test's wrappers (failed one at a time).
ss_add_test(report_plot_oom SOURCES test_plot_oom.c TIMEOUT 120)
target_link_options(report_plot_oom PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)
