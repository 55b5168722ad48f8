# Parity against the reference fixtures: the only binary that links LibTorch (to read the
# torch.save'd fixtures); the libraries under test stay torch-free.
add_executable(parity_test parity_test.cpp golden.cpp catch_main.cpp)
target_link_libraries(parity_test PRIVATE floc_eval floc_filters floc_geometry floc_testing
                      Catch2::Catch2 "${TORCH_LIBRARIES}")
catch_discover_tests(parity_test TEST_PREFIX "parity:"
  PROPERTIES ENVIRONMENT "FLOC_GOLDEN_DIR=${FLOC_GOLDEN_DIR}")

# End-to-end tests of the floc executable (bad input, contracts).
add_executable(cli_test cli_test.cpp catch_main.cpp)
target_link_libraries(cli_test PRIVATE floc_synth floc_data floc_testing Catch2::Catch2 nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE FLOC_BINARY="$<TARGET_FILE:floc>" FLOC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(cli_test floc)
catch_discover_tests(cli_test TEST_PREFIX "cli:")

# Observation networks against the reference fixtures.
add_executable(models_parity_test models_parity_test.cpp catch_main.cpp)
target_link_libraries(models_parity_test PRIVATE floc_models floc_testing Catch2::Catch2)
catch_discover_tests(models_parity_test TEST_PREFIX "models_parity:"
  PROPERTIES ENVIRONMENT "FLOC_GOLDEN_DIR=${FLOC_GOLDEN_DIR}")

# Every config under experiments/ loads with its loader.
add_executable(configs_test configs_test.cpp catch_main.cpp)
target_link_libraries(configs_test PRIVATE floc_train floc_pretrain floc_synth floc_testing Catch2::Catch2)
target_compile_definitions(configs_test PRIVATE FLOC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
catch_discover_tests(configs_test TEST_PREFIX "configs:")
