# Environments: the pendulum on SUNDIALS CVODE, the tactile pole platform on Bullet.
srl_add_module(NAME srl_world DEPS srl_core SUNDIALS::cvode PkgConfig::BULLET)
# Its vector kernels must round like SUNDIALS' own (no fused multiply-add).
set_source_files_properties(small_nvector.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
