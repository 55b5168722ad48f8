# floc::train: the observation-model training loop. The tests that start the executable (data
# parallel, flags) are in tests/train_cli_test.cpp.
floc_module(floc_train
  SOURCES trainer.cpp
  DEPS floc_dist floc_eval_models floc_models floc_data_torch nlohmann_json::nlohmann_json
  TEST_DEPS floc_synth floc_testing_train_set
  TESTS train_test.cpp)
