# libFuzzer targets (issue 16): the scenario loader (fuzz_scenario) and the CSV table and
# STL readers (fuzz_tables). libFuzzer needs clang; the project's compiler may be gcc, so the
# core sources are compiled a second time here with clang, instrumented for the fuzzer and
# ASan/UBSan, into build/tests/fuzz/. Without clang (or with -DSTAGESEP_FUZZ=OFF) the
# fuzz tests are still registered and exit 77: ctest shows them as skipped.
#
# The test fuzz_*_short runs each target for about 30 s with a fixed seed on a copy of its
# seed corpus (the issue's "about 60 s" of fuzzing per suite run, shared by the two targets) (examples/*.yaml for the scenario target). Long runs: docs/validation.md.
option(STAGESEP_FUZZ "Build the libFuzzer targets with clang when clang is available" ON)
find_program(STAGESEP_CLANG NAMES clang clang-16 clang-15 clang-14)

set(fuzz_dir ${CMAKE_CURRENT_BINARY_DIR})
set(fuzz_supp ${CMAKE_SOURCE_DIR}/.ci/lsan.supp)
# 30 s per target in the normal build (the two together are the suite's 60 s of fuzzing). The fuzz binaries are compiled here with clang and
# their own ASan/UBSan whatever the build type, so the sanitizer build (scripts/test.sh's
# second pass) would run the very same binaries again: there 15 s, the regressions and the
# seeds plus a short search, keeps the pass meaningful without doubling the suite's minute.
if(STAGESEP_SANITIZE)
  set(fuzz_seconds 15)
else()
  set(fuzz_seconds 30)
endif()

set(fuzz_ok OFF)
if(STAGESEP_FUZZ AND STAGESEP_CLANG)
  execute_process(COMMAND ${STAGESEP_CLANG} -fsanitize=fuzzer -x c -o /dev/null -
    INPUT_FILE ${CMAKE_CURRENT_SOURCE_DIR}/probe.c RESULT_VARIABLE probe_rc OUTPUT_QUIET ERROR_QUIET)
  if(probe_rc EQUAL 0)
    set(fuzz_ok ON)
  endif()
endif()

if(fuzz_ok)
  file(GLOB_RECURSE fuzz_core_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/core/src/*.c)
  list(FILTER fuzz_core_sources EXCLUDE REGEX "/src/cli/")
  # the core's own definitions (SS_VERSION ...), as the normal build compiles it
  get_target_property(fuzz_defs stagesep_core INTERFACE_COMPILE_DEFINITIONS)
  list(TRANSFORM fuzz_defs PREPEND "-D")
  set(fuzz_cflags -std=c11 -g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined
    -fno-sanitize-recover=undefined -w
    -I${CMAKE_SOURCE_DIR}/core/include -I${CMAKE_SOURCE_DIR}/core/src
    -I${UDUNITS2_INCLUDE_DIR} -I${RANDOM123_INCLUDE_DIR}
    ${FYAML_CFLAGS} ${ODE_CFLAGS} ${CCD_CFLAGS}
    ${fuzz_defs}
    -DSS_PLUGIN_DIR="${STAGESEP_BUILD_PLUGIN_DIR}")
  set(fuzz_libs ${FYAML_LDFLAGS} ${ODE_LDFLAGS} ${CCD_LDFLAGS} ${UDUNITS2_LIBRARY} -ldl -lm -lpthread)
  set(fuzz_objects "")
  foreach(src ${fuzz_core_sources} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_scenario.c ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_tables.c)
    file(RELATIVE_PATH rel ${CMAKE_SOURCE_DIR} ${src})
    string(REPLACE "/" "_" objname ${rel})
    set(obj ${fuzz_dir}/obj/${objname}.o)
    add_custom_command(OUTPUT ${obj}
      COMMAND ${STAGESEP_CLANG} ${fuzz_cflags} -MD -MF ${obj}.d -c ${src} -o ${obj}
      DEPENDS ${src} DEPFILE ${obj}.d
      COMMENT "clang (fuzzer) ${rel}" VERBATIM COMMAND_EXPAND_LISTS)
    if(src MATCHES "/tests/fuzz/")
      get_filename_component(target ${src} NAME_WE)
      set(${target}_object ${obj})
    else()
      list(APPEND fuzz_objects ${obj})
    endif()
  endforeach()
  file(MAKE_DIRECTORY ${fuzz_dir}/obj)
  foreach(target fuzz_scenario fuzz_tables)
    add_custom_command(OUTPUT ${fuzz_dir}/${target}
      COMMAND ${STAGESEP_CLANG} -fsanitize=fuzzer,address,undefined ${${target}_object} ${fuzz_objects}
              ${fuzz_libs} -o ${fuzz_dir}/${target}
      DEPENDS ${${target}_object} ${fuzz_objects}
      COMMENT "clang (fuzzer) link ${target}" VERBATIM COMMAND_EXPAND_LISTS)
    add_custom_target(${target}_build ALL DEPENDS ${fuzz_dir}/${target})
  endforeach()
  # the scenario target needs the plugins of the build (it names SS_PLUGIN_DIR)
  if(TARGET stagesep_all_plugins)
    add_dependencies(fuzz_scenario_build stagesep_all_plugins)
  endif()
endif()

# Seed corpora: the examples for the scenario loader; for the tables, a few CSV and STL
# files written by seed_tables.sh (the first byte of an input selects the reader).
set(fuzz_env
  "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:fast_unwind_on_malloc=0"
  "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1"
  "LSAN_OPTIONS=suppressions=${fuzz_supp}")
foreach(target fuzz_scenario fuzz_tables)
  if(fuzz_ok)
    add_test(NAME ${target}_short
      COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_short.sh ${fuzz_dir}/${target} ${CMAKE_SOURCE_DIR} ${fuzz_seconds}
      WORKING_DIRECTORY ${fuzz_dir})
    set_tests_properties(${target}_short PROPERTIES ENVIRONMENT "${fuzz_env}"
      TIMEOUT 240 SKIP_RETURN_CODE 77)
  else()
    add_test(NAME ${target}_short COMMAND sh -c "echo 'skipped: no clang with libFuzzer (or STAGESEP_FUZZ=OFF)'; exit 77")
    set_tests_properties(${target}_short PROPERTIES SKIP_RETURN_CODE 77)
  endif()
endforeach()
