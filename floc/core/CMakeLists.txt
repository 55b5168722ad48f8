floc_module(floc_core
  SOURCES config.cpp npy.cpp file_io.cpp parallel.cpp progress.cpp
  DEPS yaml-cpp spdlog::spdlog fmt::fmt opencv_core opencv_imgcodecs OpenMP::OpenMP_CXX
  TESTS config_test.cpp npy_test.cpp parallel_test.cpp)
