# Benchmarks print their figures; they are not tests. Each bench/<name>.c is one program.
# parse needs only the public interface (stagesep/stagesep.h); the others measure
# internals (the clearance queries, the run's recorder, the worker's envelope recorder, the
# report) and get core/src.
set(bench_public_only parse)
file(GLOB bench_sources ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
foreach(src ${bench_sources})
  get_filename_component(n ${src} NAME_WE)
  add_executable(bench_${n} ${src})
  if(n IN_LIST bench_public_only)
    target_link_libraries(bench_${n} PRIVATE stagesep_core)
  else()
    target_link_libraries(bench_${n} PRIVATE stagesep_internal)
  endif()
  # a benchmark writes in its own folder of the build tree, as the tests do (never /tmp;
  # tests/common/sstmp.h), and removes it when it is done
  target_include_directories(bench_${n} PRIVATE ${CMAKE_SOURCE_DIR}/tests/common)
  target_compile_definitions(bench_${n} PRIVATE SS_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    SS_TEST_TMPDIR_DEFAULT="${CMAKE_CURRENT_BINARY_DIR}/tmp/bench_${n}")
endforeach()
