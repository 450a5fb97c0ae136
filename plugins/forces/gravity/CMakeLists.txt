stagesep_add_plugin(gravity SOURCES gravity.c)
