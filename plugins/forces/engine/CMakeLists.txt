stagesep_add_plugin(engine SOURCES engine.c)
