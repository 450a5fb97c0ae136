# Plugin ABI refusals: each broken plugin in its own folder; the test runs the tool on a
# scenario that names the folder and checks the message and the exit status. A plugin's
# file is named after its plugin (<name>.so): the loader opens only that file.
set(bad_root ${CMAKE_CURRENT_BINARY_DIR}/bad)
set(bad_targets)
foreach(case ABI ABISYM NOENTRY NULLCB DEFAULT DUP_A DUP_B MISNAMED)
  string(TOLOWER ${case} lc)
  set(name bad_${lc})
  set(folder ${bad_root}/${lc})
  set(pname bad${lc})
  set(fname bad${lc})
  if(case MATCHES "^DUP_")
    # the same plugin name in two folders
    set(pname baddup)
    set(fname baddup)
  elseif(case STREQUAL "MISNAMED")
    # file badmisnamed.so whose descriptor says 'spring', a name already taken
    set(pname spring)
  endif()
  add_library(${name} MODULE bad/bad_plugins.c)
  set_target_properties(${name} PROPERTIES PREFIX "" OUTPUT_NAME ${fname} LIBRARY_OUTPUT_DIRECTORY ${folder}
                        C_VISIBILITY_PRESET hidden)
  target_compile_definitions(${name} PRIVATE CASE_${case} PLUGIN_NAME="${pname}")
  target_link_libraries(${name} PRIVATE stagesep_headers)
  list(APPEND bad_targets ${name})
endforeach()
# not a shared object at all
file(MAKE_DIRECTORY ${bad_root}/notso)
file(WRITE ${bad_root}/notso/badnotso.so "this is a text file, not an ELF shared object\n")

ss_add_test(abi_refusals SOURCES refusals.c TIMEOUT 120)
target_compile_definitions(abi_refusals PRIVATE SS_BAD_ROOT="${bad_root}")
add_dependencies(abi_refusals ${bad_targets} bad_marker)

# Faulty mechanisms for the single-run containment tests (faults.c): each one misbehaves
# from t >= at on. All in one folder that the test scenarios name in plugin_paths, with the
# marker plugin, whose start-up code leaves a file when (and only when) it is opened.
set(fault_dir ${CMAKE_CURRENT_BINARY_DIR}/faults)
set(fault_targets)
foreach(case SEGV ABORT EXIT LOOP NAN FLAKY MARKER)
  string(TOLOWER ${case} lc)
  set(name fault${lc})
  add_library(${name} MODULE faults/fault_plugins.c)
  set_target_properties(${name} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${fault_dir} C_VISIBILITY_PRESET hidden)
  target_compile_definitions(${name} PRIVATE CASE_${case} PLUGIN_NAME="${name}")
  target_link_libraries(${name} PRIVATE stagesep_headers m)
  list(APPEND fault_targets ${name})
endforeach()
add_custom_target(bad_marker DEPENDS ${fault_targets})

ss_add_test(abi_faults SOURCES faults.c TIMEOUT 300)
target_compile_definitions(abi_faults PRIVATE SS_FAULT_DIR="${fault_dir}" SS_BAD_ROOT="${bad_root}")
add_dependencies(abi_faults ${fault_targets})

ss_add_test(abi_loader SOURCES loader.c TIMEOUT 120)
target_compile_definitions(abi_loader PRIVATE SS_FAULT_DIR="${fault_dir}")
add_dependencies(abi_loader ${fault_targets})

# ABI 1.0 compatibility: the spring plugin as it was at ABI 1.0, compiled against the frozen
# copy of the 1.0 header (never the current one), must load into today's host and give the
# same results as today's spring (upgrade.c).
set(abi10_dir ${CMAKE_CURRENT_BINARY_DIR}/abi1_0)
add_library(spring_abi10 MODULE abi1_0/spring_abi10.c)
set_target_properties(spring_abi10 PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${abi10_dir}
                      C_VISIBILITY_PRESET hidden C_STANDARD 11)
target_include_directories(spring_abi10 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/abi1_0)
target_link_libraries(spring_abi10 PRIVATE m)
ss_add_test(abi_upgrade SOURCES upgrade.c TIMEOUT 300)
target_compile_definitions(abi_upgrade PRIVATE SS_ABI10_DIR="${abi10_dir}")
add_dependencies(abi_upgrade spring_abi10 stagesep_all_plugins)

# Hopeless values warned at validate by the plugin that can judge them (issue 16).
ss_add_test(abi_hopeless SOURCES hopeless.c TIMEOUT 120)
add_dependencies(abi_hopeless stagesep_all_plugins)

# plugins --check: one good and four faulty mechanisms (check/check_plugins.c), a faulty
# force model, integrators, and the in-tree plugins (check.c).
set(check_dir ${CMAKE_CURRENT_BINARY_DIR}/check)
set(check_targets)
foreach(case GOOD IMPURE MOMENTUM KINK NAN)
  string(TOLOWER ${case} lc)
  add_library(check${lc} MODULE check/check_plugins.c)
  set_target_properties(check${lc} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${check_dir} C_VISIBILITY_PRESET hidden)
  target_compile_definitions(check${lc} PRIVATE CASE_${case} PLUGIN_NAME="check${lc}")
  target_link_libraries(check${lc} PRIVATE stagesep_headers m)
  list(APPEND check_targets check${lc})
endforeach()
# a force model with a fault: the force check is not only for mechanisms
add_library(checkforce MODULE check/check_plugins.c)
set_target_properties(checkforce PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${check_dir} C_VISIBILITY_PRESET hidden)
target_compile_definitions(checkforce PRIVATE CASE_NAN CASE_FORCE PLUGIN_NAME="checkforce")
target_link_libraries(checkforce PRIVATE stagesep_headers m)
list(APPEND check_targets checkforce)
# integrators: one good and five faulty (check/check_integrators.c)
foreach(case GOOD OVERSTEP EULER DENSE IGNOREFAIL GLOBAL)
  string(TOLOWER ${case} lc)
  add_library(checkint${lc} MODULE check/check_integrators.c)
  set_target_properties(checkint${lc} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${check_dir} C_VISIBILITY_PRESET hidden)
  target_compile_definitions(checkint${lc} PRIVATE CASE_${case} PLUGIN_NAME="checkint${lc}")
  target_link_libraries(checkint${lc} PRIVATE stagesep_headers m)
  list(APPEND check_targets checkint${lc})
endforeach()
ss_add_test(abi_check SOURCES check.c TIMEOUT 300)
target_compile_definitions(abi_check PRIVATE SS_CHECK_DIR="${check_dir}")
add_dependencies(abi_check ${check_targets} stagesep_all_plugins)

# Registry lifetime (issue 14): records stay put as plugins load; a scenario keeps its
# registry alive after the caller's ssRegistry_Destroy.
ss_add_test(abi_lifetime SOURCES lifetime.c TIMEOUT 120)
target_compile_definitions(abi_lifetime PRIVATE SS_CHECK_DIR="${check_dir}")
add_dependencies(abi_lifetime ${check_targets} stagesep_all_plugins)

# Out of memory in the registry (issue 14): every allocation fails in turn, never a crash
# nor a silent "not found".
ss_add_test(abi_registry_oom SOURCES registry_oom.c TIMEOUT 300)
target_link_options(abi_registry_oom PRIVATE "LINKER:--wrap=malloc,--wrap=calloc,--wrap=realloc")
add_dependencies(abi_registry_oom stagesep_all_plugins)
