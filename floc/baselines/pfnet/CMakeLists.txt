# PF-net (Karkus et al., CoRL 2018), re-implemented: the observation model and the particle
# filter cell (../shared/docs/BASELINES.md section 3).
floc_module(floc_pfnet
  SOURCES pfnet_model.cpp pfnet_filter.cpp
  DEPS floc_geometry floc_core "${TORCH_LIBRARIES}"
  TESTS pfnet_test.cpp)
