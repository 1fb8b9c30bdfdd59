# Tactile world (Bullet sub-steps), fingertip sensor model and lockstep roll-outs.
srl_add_bench(NAME srl_tactile_bench SOURCES tactile_bench.cc LIBS srl_run)

# World and sensor together in CollectRollouts: needs srl_run, which neither
# tests/runtime/world nor tests/runtime/sense links, so it is built here for now.
if(COMMAND srl_add_test)
  srl_add_test(NAME srl_tactile_rollout_tests SOURCES tactile_rollout_test.cc LIBS srl_run)
endif()
