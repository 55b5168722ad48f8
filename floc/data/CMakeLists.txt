floc_module(floc_data
  SOURCES text_io.cpp dataset.cpp builtin_scene.cpp
  DEPS floc_geometry opencv_imgproc
  TESTS data_test.cpp)
