# Gymnasium InvertedDoublePendulum-v5 on MuJoCo, built when MuJoCo is found. Its test is the `inverted-double-pendulum` env's,
# run against this plugin: one set of Gymnasium checks for both backends (the few that hold
# for ODE's integrator only say so and are skipped here).
if(NOT SPOTTER_WITH_MUJOCO)
  return()
endif()
spotter_add_plugin(mujoco-inverted-double-pendulum KIND env SOURCES mujoco_inverted_double_pendulum.cc LIBRARIES spotter-mujoco-support)
spotter_add_plugin_test(mujoco-inverted-double-pendulum KIND env SOURCES ../inverted-double-pendulum/inverted_double_pendulum_test.cc
                        LIBRARIES spotter-planar)
if(TARGET test-env-mujoco-inverted-double-pendulum)
  target_compile_definitions(test-env-mujoco-inverted-double-pendulum PRIVATE SPOTTER_ENV_NAME="mujoco-inverted-double-pendulum"
                             SPOTTER_ENV_MUJOCO=1)
endif()
