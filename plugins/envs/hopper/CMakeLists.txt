# Gymnasium Hopper-v5 on ODE.
spotter_add_plugin(hopper KIND env SOURCES hopper.cc LIBRARIES spotter-ode-support)
spotter_add_plugin_test(hopper KIND env SOURCES hopper_test.cc LIBRARIES spotter-ode-support)
