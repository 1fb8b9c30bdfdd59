# Roll-outs, the iteration loop, evaluation, checkpoints, `simulate`.
srl_add_module(NAME srl_run DEPS srl_graph srl_world srl_sense srl_encode srl_learn srl_report)
