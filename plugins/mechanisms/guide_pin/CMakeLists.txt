stagesep_add_plugin(guide_pin SOURCES guide_pin.c)
