# LASER (Min et al., CVPR 2022), re-implemented: boundary-point PointNet codebooks, latent
# rendering, the image branch, the losses, training, the localizer and the tracking volumes
# (../shared/docs/BASELINES.md section 4).
floc_module(floc_laser
  SOURCES laser_render.cpp laser_model.cpp laser_run.cpp
  DEPS floc_models floc_eval floc_data_torch floc_data floc_geometry floc_core "${TORCH_LIBRARIES}"
  TEST_DEPS floc_synth floc_testing_train_set
  TESTS laser_test.cpp)
