# The MuJoCo backend of the planar robots; a static library, not a plugin: the MJCF generator
# (mjcf.h) and the model stepped by MuJoCo (mujoco_model.h). Built when MuJoCo is found.
if(NOT SPOTTER_WITH_MUJOCO)
  return()
endif()
add_library(spotter-mujoco-support STATIC mjcf.cc mujoco_model.cc)
target_include_directories(spotter-mujoco-support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spotter-mujoco-support PUBLIC spotter_core spotter-planar spotter_mujoco
                      PRIVATE spotter_warnings)

if(SPOTTER_BUILD_TESTS)
  add_executable(test-mujoco-support mujoco_model_test.cc)
  target_link_libraries(test-mujoco-support PRIVATE spotter-mujoco-support spotter_warnings
                        GTest::gtest_main)
  gtest_discover_tests(test-mujoco-support TEST_PREFIX "env.mujoco_support." DISCOVERY_MODE
                       PRE_TEST)
endif()
