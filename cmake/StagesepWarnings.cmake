# Warnings are errors everywhere in the project (plugins and tests included).
set(STAGESEP_WARNINGS -Wall -Wextra -Werror -Wshadow -Wpointer-arith -Wstrict-prototypes
    -Wmissing-prototypes -Wno-unused-parameter -Wvla -Wformat=2)
add_compile_options(${STAGESEP_WARNINGS})
