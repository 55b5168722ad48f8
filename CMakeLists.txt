cmake_minimum_required(VERSION 3.18)
project(floc CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FLOC_NATIVE "Compile for the host CPU (-march=native): AVX2/FMA for the CPU core" ON)
option(FLOC_BUILD_TESTS "Build the Catch2 test binaries" ON)
# The seeded parity fixtures live in the repository (tests/golden/f3loc, about 9 MB). A folder
# with the full fixtures (parameters stored instead of their recipe) works the same.
set(FLOC_GOLDEN_DIR "${CMAKE_SOURCE_DIR}/tests/golden" CACHE PATH
    "Folder holding the reference parity fixtures (f3loc/*.pt)")

# A unity build compiles each target's sources in batches (FLOC_UNITY_BATCH) as one translation
# unit: LibTorch's headers cost most of a torch-using file's compile time, and a batch parses and
# instantiates them once (four of the pre-training methods: 69 s of CPU apart, 21 s as one unit).
# Turn it off to find which file a build error's name clash comes from, or to recompile single
# files while editing.
option(FLOC_UNITY "Unity build: compile each target's sources in batches" ON)
set(FLOC_UNITY_BATCH 8 CACHE STRING "Sources per unity batch (0: a target's sources in one)")
if(FLOC_UNITY)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE ${FLOC_UNITY_BATCH})
endif()

# ccache unless a launcher was given (-DCMAKE_CXX_COMPILER_LAUNCHER=..., e.g. a timing wrapper).
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  # ccache caches a compile that uses a precompiled header only with this sloppiness.
  set(CMAKE_CXX_COMPILER_LAUNCHER
      "${CMAKE_COMMAND};-E;env;CCACHE_SLOPPINESS=pch_defines,time_macros;${CCACHE_PROGRAM}")
endif()

if(FLOC_NATIVE)
  add_compile_options(-march=native)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs ximgproc)
# igraph through pkg-config: its CMake package also demands the static-link dependencies
# (libarpack2-dev, ...), which linking the shared library does not need.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IGRAPH REQUIRED IMPORTED_TARGET igraph>=0.10)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# LibTorch (imported targets must be visible from every module that links it).
find_package(Torch REQUIRED)
if(FLOC_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(CTest)
  include(Catch)
endif()

# One library per module; includes are from the repository root ("floc/core/error.h").
function(floc_module name)
  cmake_parse_arguments(M "SLOW_TESTS" "" "SOURCES;DEPS;TESTS;TEST_DEPS" ${ARGN})
  add_library(${name} STATIC ${M_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${M_DEPS})
  if(FLOC_BUILD_TESTS AND M_TESTS)
    add_executable(${name}_test ${M_TESTS})
    target_link_libraries(${name}_test PRIVATE ${name} ${M_TEST_DEPS} floc_testing floc_catch_main)
    if(M_SLOW_TESTS)
      floc_discover_tests(${name}_test "${name}:" SLOW)
    else()
      floc_discover_tests(${name}_test "${name}:")
    endif()
  endif()
endfunction()

# Registers every TEST_CASE of a test binary with CTest. `-w NoTests` makes an entry whose
# name matches no test case fail (Catch2 exits 2) instead of passing with nothing run. Test
# names must not contain ';' (CMake's list separator splits them): .ci/run checks the count.
# With SLOW, the binary's test cases tagged [slow] get the CTest label `slow`, which
# scripts/test.sh leaves out unless asked (--slow); CI runs them.
function(floc_discover_tests target prefix)
  cmake_parse_arguments(D "SLOW" "" "" ${ARGN})
  set(env "FLOC_GOLDEN_DIR=${FLOC_GOLDEN_DIR}")
  if(D_SLOW)
    catch_discover_tests(${target} TEST_PREFIX "${prefix}" TEST_SPEC "~[slow]"
      EXTRA_ARGS -w NoTests PROPERTIES ENVIRONMENT "${env}")
    catch_discover_tests(${target} TEST_PREFIX "${prefix}" TEST_SPEC "[slow]"
      EXTRA_ARGS -w NoTests PROPERTIES ENVIRONMENT "${env}" LABELS slow)
  else()
    catch_discover_tests(${target} TEST_PREFIX "${prefix}" EXTRA_ARGS -w NoTests
      PROPERTIES ENVIRONMENT "${env}")
  endif()
endfunction()

if(FLOC_BUILD_TESTS)
  # One Catch2 main for every test binary (compiling it is ~1 min of a clean build each time).
  add_library(floc_catch_main OBJECT tests/catch_main.cpp)
  target_link_libraries(floc_catch_main PUBLIC Catch2::Catch2)
  add_library(floc_testing STATIC tests/testing.cpp)
  target_include_directories(floc_testing PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(floc_testing PUBLIC floc_core Catch2::Catch2)
  target_compile_definitions(floc_testing PRIVATE FLOC_DEFAULT_GOLDEN_DIR="${FLOC_GOLDEN_DIR}")
  # The tiny training set shared by floc_train_test, the baselines' tests and tests/train_cli_test.
  add_library(floc_testing_train_set STATIC tests/train_set.cpp)
  target_link_libraries(floc_testing_train_set PUBLIC floc_testing floc_synth floc_models)
endif()

# The modules, each a folder with its CMakeLists.txt, in dependency order.
set(floc_dirs floc/core floc/geometry floc/plan filters floc/data floc/synth floc/models
    floc/baselines/pfnet floc/baselines/laser floc/dist floc/eval floc/train pretrain floc/cli)
if(FLOC_BUILD_TESTS)
  list(APPEND floc_dirs tests)
endif()
foreach(dir IN LISTS floc_dirs)
  add_subdirectory(${dir})
endforeach()

# A precompiled <torch/torch.h> for every target that uses LibTorch: parsing it is 5 of a torch
# file's 14 s (crl.cpp: 14.4 s of CPU, 9.2 with the header precompiled; the header itself 22 s,
# compiled once). The targets share one precompiled header (REUSE_FROM), so they share its
# flags; their definitions differ only in macros the header does not read. FLOC_TORCH_PCH=OFF
# turns it off.
function(floc_links_torch out tgt)
  set(${out} FALSE PARENT_SCOPE)
  get_target_property(libs ${tgt} LINK_LIBRARIES)
  foreach(lib IN LISTS libs)
    if(lib MATCHES "torch")
      set(${out} TRUE PARENT_SCOPE)
      return()
    endif()
    if(TARGET ${lib} AND lib MATCHES "^floc_")
      floc_links_torch(found ${lib})
      if(found)
        set(${out} TRUE PARENT_SCOPE)
        return()
      endif()
    endif()
  endforeach()
endfunction()
option(FLOC_TORCH_PCH "Precompile <torch/torch.h> for the LibTorch-using targets" ON)
if(FLOC_TORCH_PCH)
  add_library(floc_torch_pch STATIC cmake/pch_anchor.cpp)
  # Linked as floc_models is, so that its compile flags (-fopenmp, definitions) are theirs.
  target_link_libraries(floc_torch_pch PUBLIC floc_core "${TORCH_LIBRARIES}")
  target_precompile_headers(floc_torch_pch PRIVATE <torch/torch.h>)
  foreach(dir IN LISTS floc_dirs ITEMS .)  # the modules' targets and the test support here
    get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
    foreach(tgt IN LISTS targets)
      get_target_property(type ${tgt} TYPE)
      if(tgt STREQUAL "floc_torch_pch" OR NOT type MATCHES "LIBRARY|EXECUTABLE")
        continue()
      endif()
      floc_links_torch(uses ${tgt})
      if(uses)
        target_precompile_headers(${tgt} REUSE_FROM floc_torch_pch)
        target_compile_options(${tgt} PRIVATE -Winvalid-pch)  # say so if it goes unused
      endif()
    endforeach()
  endforeach()
endif()
