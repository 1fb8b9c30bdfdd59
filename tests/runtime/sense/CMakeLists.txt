srl_add_module_tests(NAME srl_sense_tests LIBS srl_sense)
