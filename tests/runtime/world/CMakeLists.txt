srl_add_module_tests(NAME srl_world_tests LIBS srl_world)
