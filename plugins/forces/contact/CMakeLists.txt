stagesep_add_plugin(contact SOURCES contact.c)
