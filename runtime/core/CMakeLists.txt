# Shared value types and interfaces of the run-time stages: RNG streams, images, components.
srl_add_module(NAME srl_core DEPS Eigen3::Eigen)
