stagesep_add_plugin(spring SOURCES spring.c)
