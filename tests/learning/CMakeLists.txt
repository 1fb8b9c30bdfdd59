# Learning over several seeds: up to two hours each, labelled `slow` and left out of the
# default `scripts/test` run (`scripts/test -L slow` runs them).
srl_add_test(NAME srl_learning_tests SOURCES pendulum_learning_test.cc tactile_learning_test.cc
             LIBS srl_run LABELS slow)
