# PPO on libtorch (autograd backend, parameter storage) and the hand-written passes of
# agents/common (fast backend).
find_package(Torch 1.13 REQUIRED)

# PPO's own pieces (its loss by hand and by autograd), compiled once for the plugin and its test.
add_library(spotter-ppo-internal STATIC loss.cc torch_backend.cc)
target_link_libraries(spotter-ppo-internal PUBLIC spotter-agent-common spotter_core torch
                      PRIVATE spotter_warnings)

spotter_add_plugin(ppo KIND agent SOURCES ppo.cc LIBRARIES spotter-ppo-internal)
spotter_add_plugin_test(ppo KIND agent SOURCES ppo_test.cc LIBRARIES spotter-ppo-internal)
