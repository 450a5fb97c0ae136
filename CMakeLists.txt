cmake_minimum_required(VERSION 3.20)
project(stagesep VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(STAGESEP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STAGESEP_TESTS "Build the test suite" ON)
# The MPI campaign driver (issue 13, mc/campaign_ranks.c): AUTO builds it when an MPI C library
# is found, ON requires it (a clear error when missing), OFF leaves it out. Without it
# everything else builds and the MPI tests report themselves skipped.
set(STAGESEP_MPI AUTO CACHE STRING "MPI campaign driver: AUTO (when MPI is found), ON (required) or OFF")
set_property(CACHE STAGESEP_MPI PROPERTY STRINGS AUTO ON OFF)

include(GNUInstallDirs)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/StagesepWarnings.cmake)
# Optimised builds use -O3 (after CMake's -O2, so it wins): the integration loop and the
# plugins' force evaluations are the hot path of every campaign (bench/core_overhead).
# No -ffast-math: results stay IEEE-exact and reproducible across builds.
add_compile_options($<$<CONFIG:RelWithDebInfo,Release>:-O3>)

# One layout for the build tree and the install tree, so the tool finds its plugins
# relative to its own executable in both: bin/stagesep and lib/stagesep/plugins/*.so
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(STAGESEP_PLUGIN_SUBDIR ${CMAKE_INSTALL_LIBDIR}/stagesep/plugins)
set(STAGESEP_BUILD_PLUGIN_DIR ${CMAKE_BINARY_DIR}/${STAGESEP_PLUGIN_SUBDIR})
file(MAKE_DIRECTORY ${STAGESEP_BUILD_PLUGIN_DIR})

find_package(PkgConfig REQUIRED)
pkg_check_modules(FYAML REQUIRED IMPORTED_TARGET libfyaml)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(CCD REQUIRED IMPORTED_TARGET ccd)
find_path(UDUNITS2_INCLUDE_DIR udunits2.h PATH_SUFFIXES udunits2 REQUIRED)
find_library(UDUNITS2_LIBRARY udunits2 REQUIRED)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)

set(STAGESEP_HAVE_MPI OFF)
if(NOT STAGESEP_MPI STREQUAL "AUTO" AND NOT STAGESEP_MPI)
  message(STATUS "MPI campaign driver: off (STAGESEP_MPI=${STAGESEP_MPI})")
else()
  find_package(MPI COMPONENTS C QUIET)
  if(MPI_C_FOUND AND MPIEXEC_EXECUTABLE)
    set(STAGESEP_HAVE_MPI ON)
    message(STATUS "MPI campaign driver: on (MPI ${MPI_C_VERSION}, ${MPIEXEC_EXECUTABLE})")
  elseif(STAGESEP_MPI STREQUAL "AUTO")
    message(STATUS "MPI campaign driver: off (no MPI C library and mpiexec found; "
      "scripts/install-deps.sh installs libopenmpi-dev and openmpi-bin)")
  else()
    message(FATAL_ERROR "STAGESEP_MPI=${STAGESEP_MPI} asks for the MPI campaign driver, but no MPI C "
      "library with its mpiexec was found. Install Debian's libopenmpi-dev and openmpi-bin "
      "(scripts/install-deps.sh does), or configure with -DSTAGESEP_MPI=AUTO or OFF.")
  endif()
endif()

# GSL's quasi-random sequences (gsl_qrng_sobol): the base samples of mc --sampling sobol.
# Optional: without it the Sobol' design uses Latin hypercube base samples and says so.
find_package(GSL QUIET)
set(STAGESEP_HAVE_GSL OFF)
if(GSL_FOUND)
  set(STAGESEP_HAVE_GSL ON)
  message(STATUS "Sobol' sequence for mc --sampling sobol: on (GSL ${GSL_VERSION})")
else()
  message(STATUS "Sobol' sequence for mc --sampling sobol: off (GSL not found; the design uses Latin "
    "hypercube base samples; scripts/install-deps.sh installs libgsl-dev)")
endif()

if(STAGESEP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/StagesepPlugin.cmake)

add_subdirectory(core)
add_subdirectory(plugins)
add_subdirectory(bench)
if(STAGESEP_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# --- package for out-of-tree plugins -------------------------------------------------
include(CMakePackageConfigHelpers)
set(STAGESEP_CORE_ARCHIVE ${CMAKE_STATIC_LIBRARY_PREFIX}stagesep_core${CMAKE_STATIC_LIBRARY_SUFFIX})
configure_package_config_file(cmake/stagesepConfig.cmake.in
  ${CMAKE_BINARY_DIR}/stagesepConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/stagesep)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/stagesepConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/stagesepConfig.cmake ${CMAKE_BINARY_DIR}/stagesepConfigVersion.cmake
  cmake/StagesepPlugin.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/stagesep)
# The .pc file derives its prefix from its own folder (<prefix>/<libdir>/pkgconfig), so the
# install is relocatable (cmake --install --prefix X).
file(RELATIVE_PATH STAGESEP_PC_PREFIX_REL "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
string(REGEX REPLACE "/+$" "" STAGESEP_PC_PREFIX_REL "${STAGESEP_PC_PREFIX_REL}")
configure_file(cmake/stagesep.pc.in ${CMAKE_BINARY_DIR}/stagesep.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/stagesep.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
# The core library and stagesep.h, for programs that embed stagesep (docs/embedding.md):
# find_package(stagesep COMPONENTS core) -> stagesep::core, or pkg-config stagesep-core.
# Static: the tool links it statically already, an embedding program then carries no
# run-time dependency on where the install lives (no RPATH to keep right when the prefix is
# moved), and the core's internal symbols are not an ABI the project would have to keep
# (stagesep.h's opaque types are the interface; STAGESEP_API_VERSION says when it changes).
# Its position-independent objects (CMAKE_POSITION_INDEPENDENT_CODE) also link into a
# shared library of the embedding program's own.
install(TARGETS stagesep_core ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
# What the static core needs at link time, for stagesep-core.pc (stagesepConfig.cmake finds
# the same again itself). GSL and MPI as the absolute files found here: their .pc names
# differ between distributions and MPI implementations.
set(STAGESEP_PC_CORE_REQUIRES "")
set(STAGESEP_PC_CORE_LIBS "${UDUNITS2_LIBRARY}")
if(STAGESEP_HAVE_GSL)
  string(APPEND STAGESEP_PC_CORE_LIBS " ${GSL_LIBRARY} ${GSL_CBLAS_LIBRARY}")
endif()
if(STAGESEP_HAVE_MPI)
  string(APPEND STAGESEP_PC_CORE_LIBS " ${MPI_C_LIBRARIES}")
endif()
string(APPEND STAGESEP_PC_CORE_LIBS " -ldl -lm")
if(STAGESEP_SANITIZE) # the sanitized core calls the sanitizers' run time
  string(APPEND STAGESEP_PC_CORE_LIBS " -fsanitize=address,undefined")
endif()
string(REPLACE ";" " " STAGESEP_PC_CORE_LIBS "${STAGESEP_PC_CORE_LIBS}")
configure_file(cmake/stagesep-core.pc.in ${CMAKE_BINARY_DIR}/stagesep-core.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/stagesep-core.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(DIRECTORY core/include/stagesep DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY schemas/ DESTINATION ${CMAKE_INSTALL_DATADIR}/stagesep/schemas)
