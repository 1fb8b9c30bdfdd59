# Encoders: raw, PCA, denoising and variational autoencoders on Eigen.
srl_add_module(NAME srl_encode DEPS srl_core)
