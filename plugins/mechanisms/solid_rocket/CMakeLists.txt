stagesep_add_plugin(solid_rocket SOURCES solid_rocket.c)
