# Shared value types and interfaces of the run-time stages: RNG streams, images, components.
add_library(srl_core random.cc component.cc)
target_include_directories(srl_core PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(srl_core PUBLIC Eigen3::Eigen)
