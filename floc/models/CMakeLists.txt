floc_module(floc_models
  SOURCES blocks.cpp resnet.cpp depth_nets.cpp state_dict.cpp train_state.cpp observation_model.cpp
          profile.cpp precision.cpp
  DEPS floc_core "${TORCH_LIBRARIES}")
