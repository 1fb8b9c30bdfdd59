srl_add_module_tests(NAME srl_kinds_tests LIBS srl_kinds srl_run)
