# Shared value types and interfaces of the run-time stages: RNG streams, images, components.
# srl_lang for lang/hash.h: one FNV-1a and SplitMix64 for run keys, checksums and seeds.
srl_add_module(NAME srl_core DEPS srl_lang srl_eigen)
# blas.cc sets OpenBLAS to one thread before main: pull it into every program that links srl_core.
target_link_options(srl_core INTERFACE "LINKER:--undefined=srl_blas_one_thread_anchor")
target_link_libraries(srl_core PRIVATE ${CMAKE_DL_LIBS})
