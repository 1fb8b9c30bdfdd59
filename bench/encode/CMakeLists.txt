srl_add_bench(NAME srl_encode_bench SOURCES encoder_bench.cc LIBS srl_encode)
