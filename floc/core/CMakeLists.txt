# The build's git commit, regenerated at every build (rewritten only when it changes).
set(FLOC_BUILD_INFO ${CMAKE_BINARY_DIR}/generated/build_info.cpp)
set(FLOC_BUILD_INFO_ARGS -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${FLOC_BUILD_INFO}
    -P ${CMAKE_SOURCE_DIR}/cmake/build_info.cmake)
execute_process(COMMAND ${CMAKE_COMMAND} ${FLOC_BUILD_INFO_ARGS})
add_custom_target(floc_build_info ALL COMMAND ${CMAKE_COMMAND} ${FLOC_BUILD_INFO_ARGS}
                  BYPRODUCTS ${FLOC_BUILD_INFO} COMMENT "floc: build commit")
floc_module(floc_core
  SOURCES allocator.cpp config.cpp npy.cpp file_io.cpp parallel.cpp progress.cpp run_log.cpp epoch_loop.cpp
          provenance.cpp json_file.cpp seed_name.cpp ${FLOC_BUILD_INFO}
  DEPS yaml-cpp spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs OpenMP::OpenMP_CXX
  TESTS config_test.cpp files_test.cpp npy_test.cpp parallel_test.cpp run_log_test.cpp epoch_loop_test.cpp)
add_dependencies(floc_core floc_build_info)
