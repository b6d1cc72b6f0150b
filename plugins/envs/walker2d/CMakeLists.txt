# Gymnasium Walker2d-v5 on ODE.
spotter_add_plugin(walker2d KIND env SOURCES walker2d.cc LIBRARIES spotter-ode-support)
spotter_add_plugin_test(walker2d KIND env SOURCES walker2d_test.cc LIBRARIES spotter-ode-support)
