srl_add_module_tests(NAME srl_batch_tests LIBS srl_batch)
