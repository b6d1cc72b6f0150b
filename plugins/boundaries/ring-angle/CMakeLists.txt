spotter_add_plugin(ring-angle KIND boundary SOURCES ring_angle.cc)
spotter_add_plugin_test(ring-angle KIND boundary SOURCES ring_angle_test.cc)
