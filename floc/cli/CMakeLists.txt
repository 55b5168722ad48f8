# Two executables, one main.cpp: floc-torch has every command; floc has those that need no
# LibTorch and hands the others to floc-torch (main.cpp), so that they start without loading it.
# main, the commands that need no LibTorch, and the helpers every command shares:
add_library(floc_cli_common OBJECT main.cpp common.cpp cmd_desdf.cpp cmd_oracle.cpp cmd_info.cpp
            cmd_bench.cpp machine_limits.cpp cmd_builtin.cpp cmd_synth.cpp cmd_tables.cpp
            cmd_figures.cpp cmd_plan.cpp)
target_include_directories(floc_cli_common PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(floc_cli_common PUBLIC floc_plan floc_eval floc_synth floc_data floc_filters
                      floc_geometry floc_core CLI11::CLI11)

add_executable(floc-torch dist_flags.cpp cmd_models.cpp cmd_room_classifier.cpp
               cmd_bench_models.cpp cmd_pretrain.cpp cmd_pfnet.cpp cmd_laser.cpp)
target_link_libraries(floc-torch PRIVATE floc_cli_common floc_pfnet floc_laser floc_pretrain
                      floc_train floc_eval_models)

add_executable(floc)
target_link_libraries(floc PRIVATE floc_cli_common)
add_dependencies(floc floc-torch)  # building floc builds what it hands commands to
