# An out-of-tree stagesep plugin, built against an installed stagesep:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/stagesep/is/installed
#   cmake --build build
#   STAGESEP_PLUGIN_PATH=$PWD/build stagesep run my_scenario.yaml
# (or name the folder in the scenario's plugin_paths).
cmake_minimum_required(VERSION 3.20)
project(pusher VERSION 1.0.0 LANGUAGES C)

find_package(stagesep REQUIRED)

stagesep_add_plugin(pusher SOURCES pusher.c)

if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(pusher PRIVATE -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes)
endif()
