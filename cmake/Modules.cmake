# srl_add_module(NAME target DIR dir [DEPS ...]): one static library from every .cc file of
# `dir` (globbed, so adding a file needs no edit here). A folder with no sources yet becomes an
# INTERFACE target with the same dependencies, so dependents link either way.
function(srl_add_module)
  cmake_parse_arguments(M "" "NAME" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
  if(sources)
    add_library(${M_NAME} STATIC ${sources})
    target_include_directories(${M_NAME} PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
    target_link_libraries(${M_NAME} PUBLIC ${M_DEPS})
  else()
    add_library(${M_NAME} INTERFACE)
    target_include_directories(${M_NAME} INTERFACE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
    target_link_libraries(${M_NAME} INTERFACE ${M_DEPS})
  endif()
endfunction()

# srl_add_module_tests(NAME target LIBS ...): one GoogleTest binary from every *_test.cc file
# of the current test folder.
function(srl_add_module_tests)
  cmake_parse_arguments(T "" "NAME" "LIBS;LABELS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
  if(sources)
    srl_add_test(NAME ${T_NAME} SOURCES ${sources} LIBS ${T_LIBS} LABELS ${T_LABELS})
  endif()
endfunction()
