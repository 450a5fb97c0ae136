stagesep_add_plugin(ball_joint SOURCES ball_joint.c)
