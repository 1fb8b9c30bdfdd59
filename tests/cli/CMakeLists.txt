# End-to-end tests of the srl executable: exit codes, golden output, runs and resumption.
srl_add_test(NAME srl_cli_tests SOURCES cli_test.cc include_root_test.cc LIBS srl_run LABELS cli)
target_compile_definitions(srl_cli_tests PRIVATE SRL_BINARY="$<TARGET_FILE:srl>")
add_dependencies(srl_cli_tests srl)

# `srl batch` end to end: the job graph, crash safety, determinism, shards, dry-run text.
srl_add_test(NAME srl_cli_batch_tests SOURCES batch_test.cc batch_claims_test.cc
             LIBS srl_report srl_core LABELS cli)
target_compile_definitions(srl_cli_batch_tests PRIVATE SRL_BINARY="$<TARGET_FILE:srl>")
add_dependencies(srl_cli_batch_tests srl)

# `srl batch` when the system refuses a write (a small tmpfs: needs root, skipped otherwise)
# and when a run folder, checkpoint or weight file is damaged.
srl_add_test(NAME srl_cli_batch_fault_tests SOURCES batch_faults_test.cc LIBS srl_report srl_core
             LABELS cli)
target_compile_definitions(srl_cli_batch_fault_tests PRIVATE SRL_BINARY="$<TARGET_FILE:srl>")
add_dependencies(srl_cli_batch_fault_tests srl)

# `srl batch --emit slurm` and `--shard auto` on a real one-node Slurm cluster
# (scripts/slurm-local); skipped (exit 77) unless root with slurm-wlm and munge installed.
add_test(NAME srl_slurm_batch
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_batch_test.sh $<TARGET_FILE:srl>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(srl_slurm_batch PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 900)

# `srl run -j` when the system stops a worker: a full disk (a small tmpfs: needs root, skipped
# otherwise), a killed worker, memory that runs out.
srl_add_test(NAME srl_cli_run_fault_tests SOURCES run_faults_test.cc LIBS srl_core LABELS cli)
target_compile_definitions(srl_cli_run_fault_tests PRIVATE SRL_BINARY="$<TARGET_FILE:srl>")
add_dependencies(srl_cli_run_fault_tests srl)
