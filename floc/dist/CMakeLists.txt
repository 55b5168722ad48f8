# floc::dist: data parallelism over c10d's Gloo process group (rank, world, collectives,
# failure detection), shared by the observation-model trainer and the pre-training.
floc_module(floc_dist
  SOURCES distributed.cpp
  DEPS floc_core "${TORCH_LIBRARIES}")
# c10d's Gloo process group is compiled only with USE_C10D_GLOO (Debian's libtorch has it).
set_source_files_properties(distributed.cpp PROPERTIES COMPILE_DEFINITIONS USE_C10D_GLOO)
