# A program that embeds stagesep, built against an installed stagesep (docs/embedding.md):
#   cmake -S examples/embed -B build -DCMAKE_PREFIX_PATH=/where/stagesep/is/installed
#   cmake --build build && build/embed examples/paper_cold.yaml out
cmake_minimum_required(VERSION 3.20)
project(stagesep_embed LANGUAGES C)
find_package(stagesep 0.1 REQUIRED COMPONENTS core)
add_executable(embed embed.c)
set_target_properties(embed PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_compile_options(embed PRIVATE -Wall -Wextra)
target_link_libraries(embed PRIVATE stagesep::core)
# The program is not next to the installed tool, so the core's default plugin folder
# (relative to the running executable) is not the installed one: hand it over explicitly.
target_compile_definitions(embed PRIVATE EMBED_PLUGIN_DIR="${STAGESEP_PLUGIN_DIR}")
