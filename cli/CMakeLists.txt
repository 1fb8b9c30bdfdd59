# The `srl` executable: subcommands, flags, progress display, exit codes.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(srl ${sources})
target_link_libraries(srl PRIVATE srl_batch)
