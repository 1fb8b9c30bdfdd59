# The batch graph: runs -> tables -> figures; input-hash cache; job pool.
srl_add_module(NAME srl_batch DEPS srl_run srl_report)
