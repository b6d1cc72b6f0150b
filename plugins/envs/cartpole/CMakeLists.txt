# Gymnasium CartPole-v1 on ODE.
spotter_add_plugin(cartpole KIND env SOURCES cartpole.cc LIBRARIES spotter-ode-support)
spotter_add_plugin_test(cartpole KIND env SOURCES cartpole_test.cc)
