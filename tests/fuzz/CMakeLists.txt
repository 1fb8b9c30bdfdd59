# libFuzzer targets over the language front end. Needs clang: scripts/fuzz configures
# build-fuzz/ with CC=clang CXX=clang++ -DSRL_BUILD_FUZZ=ON and runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SRL_BUILD_FUZZ needs clang (configure with CC=clang CXX=clang++)")
endif()

set(SRL_FUZZ_SANITIZERS address,undefined)
# Coverage instrumentation and sanitizers for the code under test, the libFuzzer driver only
# for the executable.
# (-Wshadow=local, set for g++ at the top, is unknown to clang.)
target_compile_options(srl_lang PRIVATE -fsanitize=fuzzer-no-link,${SRL_FUZZ_SANITIZERS}
                                        -fno-omit-frame-pointer -Wno-unknown-warning-option)

add_executable(fuzz_frontend fuzz_frontend.cc)
target_compile_options(fuzz_frontend PRIVATE -fsanitize=fuzzer,${SRL_FUZZ_SANITIZERS}
                                             -fno-omit-frame-pointer -Wno-unknown-warning-option)
target_link_options(fuzz_frontend PRIVATE -fsanitize=fuzzer,${SRL_FUZZ_SANITIZERS})
# The component kinds' schemas come from the catalog (runtime/kinds).
target_link_libraries(fuzz_frontend PRIVATE srl_lang srl_kinds)
