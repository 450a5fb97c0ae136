stagesep_add_plugin(latch SOURCES latch.c)
