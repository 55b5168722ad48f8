# floc::pretrain: the room style pre-training. The graph and clustering parts are torch-free
# (floc_pretrain_core, Eigen + igraph + OpenCV); the networks, the methods and the loop link
# LibTorch. A method is one file under methods/ plus its line in method_registry.cpp.
floc_module(floc_pretrain_core
  SOURCES collection.cpp cleaning.cpp constraints.cpp clustering.cpp correspondence.cpp
  DEPS floc_data floc_core PkgConfig::IGRAPH ${OpenCV_LIBS} Eigen3::Eigen OpenMP::OpenMP_CXX
  TEST_DEPS floc_synth
  TESTS pretrain_core_test.cpp)
file(GLOB FLOC_PRETRAIN_METHODS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/methods/*.cpp)
floc_module(floc_pretrain
  SOURCES networks.cpp image_bank.cpp embedding.cpp pretrain_options.cpp method_registry.cpp
          pretrainer.cpp ${FLOC_PRETRAIN_METHODS}
  DEPS floc_pretrain_core floc_dist floc_data floc_models nlohmann_json::nlohmann_json
  TEST_DEPS floc_synth floc_testing_train_set
  TESTS pretrain_test.cpp)
# GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 GEMM kernels.
set_source_files_properties(constraints.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")
