# One GoogleTest binary per library, mirroring the source tree; each folder below adds its own.
# srl_add_test(NAME name SOURCES ... LIBS ... [LABELS ...]) builds and registers one binary.
function(srl_add_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} srl_test_main)
  target_compile_definitions(${T_NAME} PRIVATE SRL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               SRL_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(labels ${T_LABELS})
  if(NOT labels)
    set(labels unit)
  endif()
  set(timeout 900)
  if("slow" IN_LIST labels)
    set(timeout 14400)  # learning over several seeds: about 2 hours portable
  endif()
  gtest_discover_tests(${T_NAME} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES LABELS "${labels}" TIMEOUT ${timeout} DISCOVERY_TIMEOUT 60)
endfunction()

# Every test binary's main: installs the component catalog's schemas, then runs the tests.
add_library(srl_test_main STATIC test_main.cc)
target_link_libraries(srl_test_main PUBLIC srl_kinds GTest::gtest)

set(SRL_TEST_DIRS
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
    cli
    results
    learning)
foreach(dir IN LISTS SRL_TEST_DIRS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
