srl_add_test(NAME srl_core_tests SOURCES random_test.cc LIBS srl_core)
