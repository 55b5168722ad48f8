floc_module(floc_data
  SOURCES text_io.cpp dataset.cpp dataset_section.cpp rooms.cpp s3d_rooms.cpp
  DEPS floc_geometry nlohmann_json::nlohmann_json opencv_imgproc opencv_imgcodecs
  TEST_DEPS floc_synth
  TESTS data_test.cpp)

# Tensors for training and evaluation (the readers above stay torch-free).
floc_module(floc_data_torch
  SOURCES torch_dataset.cpp
  DEPS floc_data "${TORCH_LIBRARIES}" opencv_imgproc opencv_imgcodecs)

# The hand-made Structured3D annotation under tests/fixtures/structured3d.
if(TARGET floc_data_test)
  target_compile_definitions(floc_data_test PRIVATE FLOC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
