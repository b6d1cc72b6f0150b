spotter_add_plugin(push KIND intervention SOURCES push.cc)
spotter_add_plugin_test(push KIND intervention SOURCES push_test.cc)
