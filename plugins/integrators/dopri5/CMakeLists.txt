stagesep_add_plugin(dopri5 SOURCES dopri5.c)
