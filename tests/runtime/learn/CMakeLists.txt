srl_add_module_tests(NAME srl_learn_tests LIBS srl_learn)
