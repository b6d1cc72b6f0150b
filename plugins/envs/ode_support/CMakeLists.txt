# Shared by the ODE env plugins; a static library, not a plugin: ODE's initialization and raw
# body states (ode_support.h), and the ODE backend of the planar robots (planar_model.h).
add_library(spotter-ode-support STATIC ode_support.cc planar_model.cc)
target_include_directories(spotter-ode-support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spotter-ode-support PUBLIC spotter_core spotter-planar PkgConfig::ODE
                      PRIVATE spotter_warnings)

# The helpers' own physics checks (armature, friction), on real ODE.
if(SPOTTER_BUILD_TESTS)
  add_executable(test-ode-support planar_model_test.cc)
  target_link_libraries(test-ode-support PRIVATE spotter-ode-support spotter_warnings
                        GTest::gtest_main)
  gtest_discover_tests(test-ode-support TEST_PREFIX "env.ode_support." DISCOVERY_MODE PRE_TEST)
endif()
