floc_module(floc_filters
  SOURCES likelihood.cpp histogram_filter.cpp mcl.cpp localizer.cpp histogram_localizer.cpp
    mcl_localizer.cpp room_prior.cpp
  DEPS floc_geometry
  TESTS filters_test.cpp room_prior_test.cpp
  SLOW_TESTS)
# GCC 12 reports a false "maybe uninitialized" inside its own AVX-512 headers for Eigen's exp.
set_source_files_properties(likelihood.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")
# The filters' inner loops run over 36 contiguous orientations: 512-bit vectors cover them in
# fewer steps where the CPU has AVX-512 (measured with floc bench-core).
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag("-mprefer-vector-width=512" FLOC_HAS_PREFER_512)
if(FLOC_NATIVE AND FLOC_HAS_PREFER_512)
  execute_process(COMMAND grep -q -m1 avx512f /proc/cpuinfo RESULT_VARIABLE FLOC_NO_AVX512)
  if(FLOC_NO_AVX512 EQUAL 0)
    target_compile_options(floc_filters PRIVATE -mprefer-vector-width=512)
  endif()
endif()
