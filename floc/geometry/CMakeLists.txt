floc_module(floc_geometry
  SOURCES pose.cpp floorplan.cpp raycast.cpp desdf.cpp camera.cpp boundary.cpp
  DEPS floc_core Eigen3::Eigen
  TESTS geometry_test.cpp desdf_test.cpp)
