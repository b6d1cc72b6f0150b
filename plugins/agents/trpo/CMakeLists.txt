# TRPO on the torch-free pieces of agents/common. The test also compiles trpo.cc, to check the
# conjugate gradient, the Fisher-vector product and the line search directly, and runs the CLI
# (cli_util.h) for the one-line parameter errors.
spotter_add_plugin(trpo KIND agent SOURCES trpo.cc LIBRARIES spotter-agent-common)
spotter_add_plugin_test(trpo KIND agent SOURCES trpo_test.cc trpo.cc LIBRARIES spotter-agent-common)
if(TARGET test-agent-trpo)
  target_include_directories(test-agent-trpo PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
  target_compile_definitions(test-agent-trpo PRIVATE SPOTTER_CLI="$<TARGET_FILE:spotter>")
  add_dependencies(test-agent-trpo spotter)
endif()
