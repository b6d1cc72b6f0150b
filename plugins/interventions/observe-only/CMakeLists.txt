spotter_add_plugin(observe-only KIND intervention SOURCES observe_only.cc)
spotter_add_plugin_test(observe-only KIND intervention SOURCES observe_only_test.cc)
