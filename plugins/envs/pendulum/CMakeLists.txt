# Gymnasium Pendulum-v1 on ODE.
spotter_add_plugin(pendulum KIND env SOURCES pendulum.cc LIBRARIES spotter-ode-support)
spotter_add_plugin_test(pendulum KIND env SOURCES pendulum_test.cc)
