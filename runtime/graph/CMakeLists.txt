# Checked experiment -> graph of components with typed ports; DOT export.
srl_add_module(NAME srl_graph DEPS srl_kinds)
