floc_module(floc_eval
  SOURCES metrics.cpp oracle.cpp figures.cpp report.cpp
  DEPS floc_filters floc_data nlohmann_json::nlohmann_json opencv_imgproc opencv_imgcodecs
  TEST_DEPS floc_synth
  TESTS eval_test.cpp)
