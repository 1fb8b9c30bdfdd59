# Tactile world (Bullet sub-steps), fingertip sensor model and lockstep roll-outs.
srl_add_bench(NAME srl_tactile_bench SOURCES tactile_bench.cc LIBS srl_run)

