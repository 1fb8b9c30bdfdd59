# NP-REPS update timing per stage, the dual's Hessian modes, a reference dgemm, and the
# embedding CV's search both ways (cv_search).
srl_add_bench(NAME srl_learn_bench SOURCES npreps_bench.cc cv_search_bench.cc
              LIBS srl_learn srl_run)
