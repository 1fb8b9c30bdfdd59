# The component catalog: each kind's keys, ports and factory; the schemas it gives the language.
srl_add_module(NAME srl_kinds DEPS srl_world srl_sense srl_encode srl_learn)
