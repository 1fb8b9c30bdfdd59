# The experiment language: links nothing numerical, so `srl check` is instant.
srl_add_module(NAME srl_lang)
