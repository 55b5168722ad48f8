floc_module(floc_train
  SOURCES trainer.cpp distributed.cpp
  DEPS floc_eval_models floc_models floc_data_torch nlohmann_json::nlohmann_json
  TEST_DEPS floc_synth
  TESTS train_test.cpp
  SLOW_TESTS)
# c10d's Gloo process group is compiled only with USE_C10D_GLOO (Debian's libtorch has it).
set_source_files_properties(distributed.cpp PROPERTIES COMPILE_DEFINITIONS USE_C10D_GLOO)
if(FLOC_BUILD_TESTS)
  # The data-parallel tests start ranks of the floc executable.
  target_compile_definitions(floc_train_test PRIVATE FLOC_BINARY="$<TARGET_FILE:floc>" FLOC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
