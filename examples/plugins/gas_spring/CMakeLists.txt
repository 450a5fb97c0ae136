# The gas-spring piston of docs/plugins.md, an out-of-tree stagesep plugin built against an
# installed stagesep:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/stagesep/is/installed
#   cmake --build build
#   stagesep plugins --check gas_spring        (with STAGESEP_PLUGIN_PATH=$PWD/build)
#   stagesep run gas_spring.yaml -o out        (the scenario names ./build in plugin_paths)
cmake_minimum_required(VERSION 3.20)
project(gas_spring VERSION 1.0.0 LANGUAGES C)

find_package(stagesep REQUIRED)

stagesep_add_plugin(gas_spring SOURCES gas_spring.c)

if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(gas_spring PRIVATE -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes)
endif()
