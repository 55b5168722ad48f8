floc_module(floc_data
  SOURCES text_io.cpp dataset.cpp
  DEPS floc_geometry opencv_imgproc
  TEST_DEPS floc_synth
  TESTS data_test.cpp)
