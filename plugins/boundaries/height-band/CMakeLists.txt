spotter_add_plugin(height-band KIND boundary SOURCES height_band.cc)
spotter_add_plugin_test(height-band KIND boundary SOURCES height_band_test.cc)
