srl_add_module_tests(NAME srl_lang_tests LIBS srl_lang)
