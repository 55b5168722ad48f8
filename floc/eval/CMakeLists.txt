floc_module(floc_eval
  SOURCES metrics.cpp oracle.cpp frame_localizer.cpp figures.cpp report.cpp stats.cpp tables.cpp
  DEPS floc_filters floc_data nlohmann_json::nlohmann_json opencv_imgproc opencv_imgcodecs
  TEST_DEPS floc_synth
  TESTS eval_test.cpp tables_test.cpp)

# Evaluation of learned observation models (LibTorch); the oracle path above stays torch-free.
floc_module(floc_eval_models
  SOURCES model_eval.cpp room_classifier.cpp
  DEPS floc_eval floc_models floc_data_torch floc_pretrain_core)
