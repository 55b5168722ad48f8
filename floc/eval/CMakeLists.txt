floc_module(floc_eval
  SOURCES metrics.cpp oracle.cpp figures.cpp report.cpp
  DEPS floc_filters floc_data nlohmann_json::nlohmann_json opencv_imgproc opencv_imgcodecs
  TESTS eval_test.cpp)
