stagesep_add_plugin(plume SOURCES plume.c)
