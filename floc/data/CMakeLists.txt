floc_module(floc_data
  SOURCES text_io.cpp dataset.cpp dataset_section.cpp rooms.cpp
  DEPS floc_geometry opencv_imgproc opencv_imgcodecs
  TEST_DEPS floc_synth
  TESTS data_test.cpp)

# Tensors for training and evaluation (the readers above stay torch-free).
floc_module(floc_data_torch
  SOURCES torch_dataset.cpp
  DEPS floc_data "${TORCH_LIBRARIES}" opencv_imgproc opencv_imgcodecs)
