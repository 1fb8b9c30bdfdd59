# Build-time facts recorded in every run manifest: srl version, git revision, compiler, flags.
find_package(Git QUIET)
set(SRL_GIT_REVISION "unknown")
if(GIT_FOUND AND EXISTS ${CMAKE_SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD
                  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                  OUTPUT_VARIABLE SRL_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET)
  if(NOT SRL_GIT_REVISION)
    set(SRL_GIT_REVISION "unknown")
  endif()
endif()
string(TOUPPER "${CMAKE_BUILD_TYPE}" _srl_build_type_upper)
set(SRL_COMPILER "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
set(SRL_CXX_FLAGS "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_srl_build_type_upper}}")
# Options added with add_compile_options change the numbers too; record them.
if(SRL_NATIVE)
  string(APPEND SRL_CXX_FLAGS " -march=native")
endif()
if(SRL_SANITIZE)
  string(APPEND SRL_CXX_FLAGS " -fsanitize=address,undefined")
endif()
string(STRIP "${SRL_CXX_FLAGS}" SRL_CXX_FLAGS)
configure_file(${CMAKE_SOURCE_DIR}/cmake/build_info.h.in ${CMAKE_BINARY_DIR}/generated/srl/build_info.h @ONLY)
