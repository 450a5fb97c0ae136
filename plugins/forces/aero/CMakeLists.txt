stagesep_add_plugin(aero SOURCES aero.c)
