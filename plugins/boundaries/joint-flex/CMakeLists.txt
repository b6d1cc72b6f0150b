spotter_add_plugin(joint-flex KIND boundary SOURCES joint_flex.cc)
spotter_add_plugin_test(joint-flex KIND boundary SOURCES joint_flex_test.cc)
