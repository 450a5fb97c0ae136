# Benchmarks print their figures; they are not tests. Each bench/<name>.c is one program.
# parse and mc need only the public interface (stagesep/stagesep.h); the others measure
# internals (the clearance queries, the run's recorder, the report) and get core/src.
set(bench_public_only parse mc)
file(GLOB bench_sources ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
foreach(src ${bench_sources})
  get_filename_component(n ${src} NAME_WE)
  add_executable(bench_${n} ${src})
  if(n IN_LIST bench_public_only)
    target_link_libraries(bench_${n} PRIVATE stagesep_core)
  else()
    target_link_libraries(bench_${n} PRIVATE stagesep_internal)
  endif()
  target_compile_definitions(bench_${n} PRIVATE SS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()
