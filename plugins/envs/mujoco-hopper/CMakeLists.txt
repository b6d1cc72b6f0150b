# Gymnasium Hopper-v5 on MuJoCo, built when MuJoCo is found. Its test is the `hopper` env's,
# run against this plugin: one set of Gymnasium checks for both backends (the few that hold
# for ODE's integrator only say so and are skipped here).
if(NOT SPOTTER_WITH_MUJOCO)
  return()
endif()
spotter_add_plugin(mujoco-hopper KIND env SOURCES mujoco_hopper.cc LIBRARIES spotter-mujoco-support)
spotter_add_plugin_test(mujoco-hopper KIND env SOURCES ../hopper/hopper_test.cc
                        LIBRARIES spotter-planar)
if(TARGET test-env-mujoco-hopper)
  target_compile_definitions(test-env-mujoco-hopper PRIVATE SPOTTER_ENV_NAME="mujoco-hopper"
                             SPOTTER_ENV_MUJOCO=1)
endif()
