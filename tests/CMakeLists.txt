# Reads the reference's torch.save'd fixtures and regenerates the seeded network parameters
# (test support shared by the two parity binaries; LibTorch).
add_library(floc_golden STATIC golden.cpp)
target_link_libraries(floc_golden PUBLIC floc_testing "${TORCH_LIBRARIES}")

# Parity against the reference fixtures: the libraries under test stay torch-free.
add_executable(parity_test parity_test.cpp)
target_link_libraries(parity_test PRIVATE floc_eval floc_filters floc_geometry floc_golden
                      floc_catch_main)
floc_discover_tests(parity_test "parity:")

# End-to-end tests of the floc executable (bad input, contracts).
add_executable(cli_test cli_test.cpp)
target_link_libraries(cli_test PRIVATE floc_synth floc_data floc_testing floc_catch_main
                      nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE FLOC_BINARY="$<TARGET_FILE:floc>"
                           FLOC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(cli_test floc)
floc_discover_tests(cli_test "cli:")

# The executable's training paths (data parallel, flags through the config); [slow] ones get the
# CTest label `slow`.
add_executable(train_cli_test train_cli_test.cpp)
target_link_libraries(train_cli_test PRIVATE floc_models floc_testing_train_set floc_catch_main
                      nlohmann_json::nlohmann_json)
target_compile_definitions(train_cli_test PRIVATE FLOC_BINARY="$<TARGET_FILE:floc>"
                           FLOC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(train_cli_test floc)
floc_discover_tests(train_cli_test "train_cli:" SLOW)

# Observation networks against the reference fixtures.
add_executable(models_parity_test models_parity_test.cpp)
target_link_libraries(models_parity_test PRIVATE floc_models floc_golden floc_catch_main)
floc_discover_tests(models_parity_test "models_parity:")

# Every config under experiments/ loads with its loader.
add_executable(configs_test configs_test.cpp)
target_link_libraries(configs_test PRIVATE floc_plan floc_pfnet floc_laser floc_train floc_pretrain floc_synth floc_testing
                      floc_testing_train_set floc_catch_main)
target_compile_definitions(configs_test PRIVATE FLOC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
floc_discover_tests(configs_test "configs:")
