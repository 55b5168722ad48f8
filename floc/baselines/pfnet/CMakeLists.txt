# PF-net (Karkus et al., CoRL 2018), re-implemented: the observation model, the particle
# filter cell, training and the evaluation localizer (../shared/docs/BASELINES.md section 3).
floc_module(floc_pfnet
  SOURCES pfnet_model.cpp pfnet_filter.cpp pfnet_run.cpp
  DEPS floc_models floc_eval floc_data floc_geometry floc_core opencv_imgcodecs opencv_imgproc Eigen3::Eigen "${TORCH_LIBRARIES}"
  TEST_DEPS floc_synth floc_testing_train_set
  TESTS pfnet_test.cpp)
