# Gymnasium Walker2d-v5 on MuJoCo, built when MuJoCo is found. Its test is the `walker2d` env's,
# run against this plugin: one set of Gymnasium checks for both backends (the few that hold
# for ODE's integrator only say so and are skipped here).
if(NOT SPOTTER_WITH_MUJOCO)
  return()
endif()
spotter_add_plugin(mujoco-walker2d KIND env SOURCES mujoco_walker2d.cc LIBRARIES spotter-mujoco-support)
spotter_add_plugin_test(mujoco-walker2d KIND env SOURCES ../walker2d/walker2d_test.cc
                        LIBRARIES spotter-planar)
if(TARGET test-env-mujoco-walker2d)
  target_compile_definitions(test-env-mujoco-walker2d PRIVATE SPOTTER_ENV_NAME="mujoco-walker2d"
                             SPOTTER_ENV_MUJOCO=1)
endif()
