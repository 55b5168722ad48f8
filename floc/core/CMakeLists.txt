floc_module(floc_core
  SOURCES allocator.cpp config.cpp npy.cpp file_io.cpp parallel.cpp progress.cpp run_log.cpp
  DEPS yaml-cpp spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs OpenMP::OpenMP_CXX
  TESTS config_test.cpp npy_test.cpp parallel_test.cpp run_log_test.cpp)
