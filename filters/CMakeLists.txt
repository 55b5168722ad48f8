floc_module(floc_filters
  SOURCES likelihood.cpp histogram_filter.cpp mcl.cpp
  DEPS floc_geometry
  TESTS filters_test.cpp)
# GCC 12 reports a false "maybe uninitialized" inside its own AVX-512 headers for Eigen's exp.
set_source_files_properties(likelihood.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")
