stagesep_add_plugin(hinge SOURCES hinge.c)
