srl_add_module_tests(NAME srl_core_tests LIBS srl_core)
