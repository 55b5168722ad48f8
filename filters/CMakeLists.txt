floc_module(floc_filters
  SOURCES likelihood.cpp histogram_filter.cpp mcl.cpp
  DEPS floc_geometry
  TESTS filters_test.cpp)
