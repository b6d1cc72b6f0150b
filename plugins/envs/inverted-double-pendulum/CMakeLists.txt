# Gymnasium InvertedDoublePendulum-v5 on ODE.
spotter_add_plugin(inverted-double-pendulum KIND env SOURCES inverted_double_pendulum.cc
                   LIBRARIES spotter-ode-support)
spotter_add_plugin_test(inverted-double-pendulum KIND env SOURCES inverted_double_pendulum_test.cc LIBRARIES spotter-ode-support)
