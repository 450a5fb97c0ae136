stagesep_add_plugin(pyro_bolt SOURCES pyro_bolt.c)
