# Pendulum dynamics, camera rendering and lockstep roll-out collection.
srl_add_bench(NAME srl_world_bench SOURCES pendulum_bench.cc LIBS srl_run)
