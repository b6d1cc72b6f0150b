add_executable(spotter main.cc cli.cc cmd_list.cc cmd_describe.cc cmd_rollout.cc cmd_train.cc
  cmd_compare.cc cmd_check.cc)
target_link_libraries(spotter PRIVATE spotter_core spotter_warnings Boost::program_options
                      nlohmann_json::nlohmann_json yaml-cpp)
set_target_properties(spotter PROPERTIES BUILD_RPATH "$ORIGIN/../lib" INSTALL_RPATH "$ORIGIN/../lib")
# The CLI is useless without its built-in plugins; build them with it.
get_property(plugin_targets GLOBAL PROPERTY SPOTTER_PLUGIN_TARGETS)
if(plugin_targets)
  add_dependencies(spotter ${plugin_targets})
endif()
install(TARGETS spotter RUNTIME DESTINATION bin)
