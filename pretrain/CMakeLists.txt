# floc::pretrain: the room style pre-training. The graph and clustering parts are torch-free
# (floc_pretrain_core, Eigen + igraph + OpenCV); the networks and the loop link LibTorch.
floc_module(floc_pretrain_core
  SOURCES collection.cpp cleaning.cpp constraints.cpp clustering.cpp
  DEPS floc_data floc_core PkgConfig::IGRAPH ${OpenCV_LIBS} Eigen3::Eigen OpenMP::OpenMP_CXX
  TESTS pretrain_core_test.cpp)
floc_module(floc_pretrain
  SOURCES networks.cpp pretrainer.cpp
  DEPS floc_pretrain_core floc_train floc_models nlohmann_json::nlohmann_json
  TEST_DEPS floc_synth
  TESTS pretrain_test.cpp)
# GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 GEMM kernels.
set_source_files_properties(constraints.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")
