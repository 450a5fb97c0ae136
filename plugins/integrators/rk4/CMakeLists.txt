stagesep_add_plugin(rk4 SOURCES rk4.c)
