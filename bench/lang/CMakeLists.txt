# The experiment language: lexing, parsing and checking a large generated file.
srl_add_bench(NAME srl_lang_bench SOURCES check_bench.cc LIBS srl_lang srl_kinds)
