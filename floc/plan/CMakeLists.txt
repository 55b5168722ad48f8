# floc::plan: the reproduction's runs composed from experiments/runs.yaml and a preset
# (torch-free).
floc_module(floc_plan
  SOURCES plan.cpp result_stage.cpp
  DEPS floc_core yaml-cpp)
