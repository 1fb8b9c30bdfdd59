# NP-REPS update timing per stage, the dual's Hessian modes, and a reference dgemm.
srl_add_bench(NAME srl_learn_bench SOURCES npreps_bench.cc LIBS srl_learn srl_run)
