spotter_add_plugin(nudge KIND intervention SOURCES nudge.cc)
spotter_add_plugin_test(nudge KIND intervention SOURCES nudge_test.cc)
