add_executable(floc main.cpp common.cpp cmd_desdf.cpp cmd_oracle.cpp cmd_info.cpp cmd_bench.cpp machine_limits.cpp cmd_builtin.cpp cmd_synth.cpp cmd_models.cpp cmd_room_classifier.cpp cmd_bench_models.cpp cmd_pretrain.cpp cmd_tables.cpp cmd_figures.cpp cmd_plan.cpp cmd_pfnet.cpp cmd_laser.cpp)
target_include_directories(floc PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(floc PRIVATE floc_pfnet floc_laser floc_plan floc_pretrain floc_train floc_eval_models floc_eval floc_synth floc_data floc_filters floc_geometry floc_core CLI11::CLI11)
