spotter_add_plugin(zero-velocity KIND intervention SOURCES zero_velocity.cc)
spotter_add_plugin_test(zero-velocity KIND intervention SOURCES zero_velocity_test.cc)
