srl_add_module_tests(NAME srl_graph_tests LIBS srl_graph)
