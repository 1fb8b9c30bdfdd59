# srl: reinforcement learning from high-dimensional sensor data.
cmake_minimum_required(VERSION 3.25)
project(srl VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SRL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SRL_WERROR "Treat warnings as errors" OFF)
option(SRL_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SRL_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(SRL_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
# srl is built from source on the machine that runs it, so the default build targets that
# machine's instruction set. Records are bit-identical for the same build on the same machine;
# SRL_PORTABLE=ON builds for any x86-64 (other CPUs may differ in the last bits either way).
option(SRL_PORTABLE "Build for any x86-64 instead of -march=native" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wno-unused-parameter)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wshadow=local)  # clang has no such level
endif()
if(SRL_WERROR)
  add_compile_options(-Werror)
endif()
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-march=native SRL_HAVE_MARCH_NATIVE)
if(NOT SRL_PORTABLE AND SRL_HAVE_MARCH_NATIVE)
  set(SRL_NATIVE ON)
  add_compile_options(-march=native)
else()
  set(SRL_NATIVE OFF)
endif()
if(SRL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    # libstdc++'s <regex> warns on its own text under the sanitizers (gcc12_sanitized_regex.h).
    add_compile_options("SHELL:-include ${PROJECT_SOURCE_DIR}/cmake/gcc12_sanitized_regex.h")
  endif()
endif()
add_link_options(LINKER:--as-needed)

include(cmake/Dependencies.cmake)
include(cmake/Version.cmake)
include(cmake/Modules.cmake)

if(SRL_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()

# One library target per folder; dependencies point down:
# cli -> batch -> run -> {graph, world, sense, encode, learn, report} -> lang.
set(SRL_MODULES
    lang
    runtime/core
    runtime/world
    runtime/sense
    runtime/encode
    runtime/learn
    runtime/report
    runtime/kinds
    runtime/graph
    runtime/run
    runtime/batch
    cli)
foreach(module IN LISTS SRL_MODULES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

if(SRL_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()
if(SRL_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(SRL_BUILD_FUZZ AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/CMakeLists.txt)
  add_subdirectory(tests/fuzz)
endif()
