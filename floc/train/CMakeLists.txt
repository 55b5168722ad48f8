floc_module(floc_train
  SOURCES trainer.cpp
  DEPS floc_dist floc_eval_models floc_models floc_data_torch nlohmann_json::nlohmann_json
  TEST_DEPS floc_synth
  TESTS train_test.cpp
  SLOW_TESTS)
if(FLOC_BUILD_TESTS)
  # The data-parallel tests start ranks of the floc executable.
  target_compile_definitions(floc_train_test PRIVATE FLOC_BINARY="$<TARGET_FILE:floc>" FLOC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
