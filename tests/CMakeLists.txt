# Tests, one folder per area (tests/<area>/CMakeLists.txt). ss_add_test() links the core
# library and passes the folders tests need as compile definitions.
# The shared verification data lives beside the project (../shared), never inside it. A
# clone elsewhere (CI's scratch folder) falls back to the workplace's copy when present.
set(ss_shared_default "${CMAKE_SOURCE_DIR}/../shared")
if(NOT EXISTS "${ss_shared_default}/verification/nesc" AND EXISTS "/work/shared/verification/nesc")
  set(ss_shared_default "/work/shared")
endif()
set(STAGESEP_SHARED_DIR "${ss_shared_default}" CACHE PATH
    "Folder with the shared verification data (verification/nesc)")
get_filename_component(STAGESEP_SHARED_DIR "${STAGESEP_SHARED_DIR}" ABSOLUTE)

find_library(CMOCKA_LIBRARY cmocka REQUIRED)

# The sanitizer options are test properties, so that `ctest` alone in a sanitizer build
# behaves as CI (scripts/test.sh) does: leaks detected, the known library leaks suppressed
# (.ci/lsan.supp says which and why), the first UBSan report fatal.
set(STAGESEP_SANITIZER_ENV
  "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:fast_unwind_on_malloc=0"
  "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1"
  "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/.ci/lsan.supp")

function(ss_add_test name)
  # PUBLIC_ONLY: the test sees include/stagesep only (stagesep.h), not the core's private
  # headers; every other test tests internals and gets core/src (stagesep_internal)
  cmake_parse_arguments(T "PUBLIC_ONLY" "TIMEOUT" "SOURCES;LIBRARIES" ${ARGN})
  foreach(src ${T_SOURCES})
    if(NOT IS_ABSOLUTE ${src})
      set(src ${CMAKE_CURRENT_SOURCE_DIR}/${src})
    endif()
    if(NOT EXISTS ${src})
      message(FATAL_ERROR "test ${name}: source ${src} is missing")
    endif()
  endforeach()
  add_executable(${name} ${T_SOURCES})
  if(T_PUBLIC_ONLY)
    target_link_libraries(${name} PRIVATE stagesep_core ${CMOCKA_LIBRARY} ${T_LIBRARIES})
  else()
    target_link_libraries(${name} PRIVATE stagesep_internal ${CMOCKA_LIBRARY} ${T_LIBRARIES})
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/common)
  target_compile_definitions(${name} PRIVATE
    SS_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    SS_BUILD_DIR="${CMAKE_BINARY_DIR}"
    SS_SHARED_DIR="${STAGESEP_SHARED_DIR}"
    SS_PLUGIN_DIR="${STAGESEP_BUILD_PLUGIN_DIR}"
    SS_TOOL="$<TARGET_FILE:stagesep>"
    SS_TEST_TMPDIR_DEFAULT="${CMAKE_CURRENT_BINARY_DIR}/tmp/${name}")
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # Each test writes its files in its own folder of the build tree (tests/common/sstmp.h),
  # never in /tmp: two runs of the suite cannot collide, and a passing test removes it.
  set_property(TEST ${name} APPEND PROPERTY ENVIRONMENT "SS_TEST_TMPDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp/${name}")
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  # ASan+UBSan at -O0 runs the same work 3-10x slower; a timeout that guards against a hang
  # (scenario_input) still catches it at 4x, while a slow-but-finite sanitizer run passes.
  if(STAGESEP_SANITIZE)
    math(EXPR T_TIMEOUT "${T_TIMEOUT} * 4")
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${T_TIMEOUT} SKIP_RETURN_CODE 77)
  if(STAGESEP_SANITIZE)
    set_property(TEST ${name} APPEND PROPERTY ENVIRONMENT ${STAGESEP_SANITIZER_ENV})
  endif()
  # plugins and the tool must be built before the tests run
  add_dependencies(${name} stagesep)
  if(TARGET stagesep_all_plugins)
    add_dependencies(${name} stagesep_all_plugins)
  endif()
endfunction()

# STAGESEP_TEST_AREAS limits the build to some areas (e.g. "physics;abi"); empty: all.
set(STAGESEP_TEST_AREAS "" CACHE STRING "test areas to build (empty: all)")
file(GLOB areas LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(a ${areas})
  get_filename_component(area ${a} NAME)
  if(STAGESEP_TEST_AREAS AND NOT area IN_LIST STAGESEP_TEST_AREAS)
    continue()
  endif()
  if(IS_DIRECTORY ${a} AND EXISTS ${a}/CMakeLists.txt)
    add_subdirectory(${a})
  endif()
endforeach()
