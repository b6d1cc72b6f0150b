# A2C on the torch-free pieces of agents/common. The test also compiles a2c.cc, to check its
# loss gradient directly, and runs the CLI (cli_util.h) for the one-line parameter errors.
spotter_add_plugin(a2c KIND agent SOURCES a2c.cc LIBRARIES spotter-agent-common)
spotter_add_plugin_test(a2c KIND agent SOURCES a2c_test.cc a2c.cc LIBRARIES spotter-agent-common)
if(TARGET test-agent-a2c)
  target_include_directories(test-agent-a2c PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
  target_compile_definitions(test-agent-a2c PRIVATE SPOTTER_CLI="$<TARGET_FILE:spotter>")
  add_dependencies(test-agent-a2c spotter)
endif()
