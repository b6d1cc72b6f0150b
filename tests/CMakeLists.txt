add_subdirectory(fixtures/plugins)

# Core pieces, and the loader against the fixtures.
add_executable(unit_tests
  unit/io_test.cc
  unit/params_test.cc
  unit/registry_test.cc
  unit/space_test.cc)
target_link_libraries(unit_tests PRIVATE spotter_core spotter_warnings GTest::gtest_main
                      GTest::gmock)
target_compile_definitions(unit_tests PRIVATE SPOTTER_FIXTURE_DIR="${SPOTTER_FIXTURE_DIR}")
get_property(fixture_targets GLOBAL PROPERTY SPOTTER_FIXTURE_TARGETS)
get_property(plugin_targets GLOBAL PROPERTY SPOTTER_PLUGIN_TARGETS)
add_dependencies(unit_tests ${fixture_targets} ${plugin_targets})
gtest_discover_tests(unit_tests TEST_PREFIX "unit." DISCOVERY_MODE PRE_TEST)
