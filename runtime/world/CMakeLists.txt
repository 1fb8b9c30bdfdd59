# Environments: the pendulum on SUNDIALS CVODE, the tactile pole platform on Bullet.
srl_add_module(NAME srl_world DEPS srl_core SUNDIALS::cvode PkgConfig::BULLET)
