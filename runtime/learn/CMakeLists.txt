# NP-REPS: kernels, transition embedding, the dual solved by Ipopt, the RFF policy.
srl_add_module(NAME srl_learn DEPS srl_core PkgConfig::IPOPT)
