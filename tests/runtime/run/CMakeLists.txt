srl_add_module_tests(NAME srl_run_tests LIBS srl_run)
