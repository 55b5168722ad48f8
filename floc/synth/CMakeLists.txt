floc_module(floc_synth
  SOURCES layout.cpp generator.cpp style.cpp scene.cpp renderer.cpp navigation.cpp episodes.cpp writer.cpp
          preview.cpp builtin_scene.cpp render_layout.cpp
  DEPS floc_data floc_geometry nlohmann_json::nlohmann_json opencv_imgproc opencv_imgcodecs
  TESTS synth_test.cpp)
