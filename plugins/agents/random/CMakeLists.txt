spotter_add_plugin(random KIND agent SOURCES random_agent.cc)
spotter_add_plugin_test(random KIND agent SOURCES random_agent_test.cc)
