# Benchmarks print their figures; they are not tests. Each bench/<name>.c is one program.
file(GLOB bench_sources ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
foreach(src ${bench_sources})
  get_filename_component(n ${src} NAME_WE)
  add_executable(bench_${n} ${src})
  target_link_libraries(bench_${n} PRIVATE stagesep_core)
  target_compile_definitions(bench_${n} PRIVATE SS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()
