spotter_add_plugin(constant KIND agent SOURCES constant_agent.cc)
spotter_add_plugin_test(constant KIND agent SOURCES constant_agent_test.cc)
