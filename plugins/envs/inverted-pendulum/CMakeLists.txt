# Gymnasium InvertedPendulum-v5 on ODE.
spotter_add_plugin(inverted-pendulum KIND env SOURCES inverted_pendulum.cc
                   LIBRARIES spotter-ode-support)
spotter_add_plugin_test(inverted-pendulum KIND env SOURCES inverted_pendulum_test.cc LIBRARIES spotter-ode-support)
