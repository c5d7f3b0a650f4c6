cmake_minimum_required(VERSION 3.25)
project(geograd VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GEOGRAD_PORTABLE "Build without -march=native" OFF)
option(GEOGRAD_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(GEOGRAD_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(GEOGRAD_BUILD_APPS "Build the geograd command-line tool" ${PROJECT_IS_TOP_LEVEL})
option(GEOGRAD_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(GEOGRAD_INSTALL "Add the install rules (find_package(geograd CONFIG) support)" ${PROJECT_IS_TOP_LEVEL})

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  # CCACHE_NOHASHDIR: share objects between build trees even with -g (the
  # consumer.add_subdirectory test builds geograd again in another directory).
  # Such objects keep the first tree's compile directory in their debug info;
  # source paths are absolute, so debuggers and sanitizers still find the code.
  # CCACHE_BASEDIR: paths inside the checkout hash as relative ones, so a second
  # clone (a git worktree, CI's clean clone) reuses the first one's objects.
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_NOHASHDIR=1 CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}
                                  ${CCACHE_PROGRAM})
endif()

option(GEOGRAD_FUZZ "Build only the libFuzzer harnesses of fuzz/ (clang; see scripts/fuzz.sh)" OFF)
if(GEOGRAD_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

include(cmake/geograd_flags.cmake)
include(cmake/geograd_dependencies.cmake)

# --- the library ---------------------------------------------------------
file(GLOB_RECURSE GEOGRAD_SOURCES CONFIGURE_DEPENDS src/*.cpp)
# The AMX bf16 GEMM: its instruction sets on that one file only (used after a runtime
# CPU check), so GEOGRAD_PORTABLE builds still run on CPUs without AMX.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag("-mamx-tile -mamx-bf16 -mavx512bf16" GEOGRAD_HAVE_AMX_FLAGS)
if(GEOGRAD_HAVE_AMX_FLAGS)
  set_source_files_properties(src/tensor/gemm_bf16_amx.cpp PROPERTIES COMPILE_OPTIONS
    "-mavx512f;-mavx512bw;-mavx512vl;-mavx512bf16;-mamx-tile;-mamx-bf16")
else()
  list(FILTER GEOGRAD_SOURCES EXCLUDE REGEX "gemm_bf16_amx\\.cpp$")
  set_source_files_properties(src/tensor/gemm_bf16.cpp PROPERTIES COMPILE_DEFINITIONS GEOGRAD_NO_AMX)
endif()
# The register-tiled neighbour GEMMs: acc += a * b must become one fused multiply-add.
set_source_files_properties(src/tensor/gemm_rows.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast")
# src/recon/cgal/ is the only code that includes CGAL. It compiles as an object library
# of its own so that CGAL::CGAL's compile flags (-frounding-math, its include paths)
# reach those files and no others (not recon's own tensor ops); geograd_core takes the
# objects and links CGAL's libraries (GMP, MPFR) without its compile flags
# ($<LINK_ONLY:>). tests/scripts/check_layers.py refuses a CGAL include elsewhere.
list(FILTER GEOGRAD_SOURCES EXCLUDE REGEX "/src/recon/cgal/")
file(GLOB_RECURSE GEOGRAD_RECON_SOURCES CONFIGURE_DEPENDS src/recon/cgal/*.cpp)
add_library(geograd_recon OBJECT ${GEOGRAD_RECON_SOURCES})
set_target_properties(geograd_recon PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(geograd_recon PRIVATE include)
target_compile_features(geograd_recon PRIVATE cxx_std_17)
target_link_libraries(geograd_recon PRIVATE Eigen3::Eigen OpenMP::OpenMP_CXX CGAL::CGAL)
# CGAL's Eigen-backed solvers (LSCM's sparse solve, jet fitting's SVD), as its
# CGAL::Eigen3_support target would define it; Eigen itself is linked above.
target_compile_definitions(geograd_recon PRIVATE CGAL_EIGEN3_ENABLED)
target_compile_options(geograd_recon PRIVATE ${GEOGRAD_PUBLIC_FLAGS} ${GEOGRAD_WARNINGS})

add_library(geograd_core STATIC ${GEOGRAD_SOURCES} $<TARGET_OBJECTS:geograd_recon>)
add_library(geograd::core ALIAS geograd_core)
set_target_properties(geograd_core PROPERTIES EXPORT_NAME core POSITION_INDEPENDENT_CODE ON)
target_include_directories(geograd_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_definitions(geograd_core PRIVATE GEOGRAD_VERSION="${PROJECT_VERSION}")
target_compile_features(geograd_core PUBLIC cxx_std_17)
target_link_libraries(geograd_core
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE OpenMeshCore nlohmann_json::nlohmann_json Spectra::Spectra $<LINK_ONLY:CGAL::CGAL>)
target_compile_options(geograd_core PUBLIC ${GEOGRAD_PUBLIC_FLAGS} PRIVATE ${GEOGRAD_WARNINGS})
target_link_options(geograd_core PUBLIC ${GEOGRAD_PUBLIC_LINK_FLAGS})
# FLANN (kd-tree kNN, src/points/knn_kdtree.cpp only): its C++ API is header-only
# templates, but the index's virtual save/load pull in LZ4 (liblz4-dev).
find_path(FLANN_INCLUDE_DIR flann/flann.hpp REQUIRED)
find_path(LZ4_INCLUDE_DIR lz4.h REQUIRED)
find_library(LZ4_LIBRARY lz4 REQUIRED)
target_link_libraries(geograd_core PRIVATE ${LZ4_LIBRARY})
# liblzf (liblzf-dev) decompresses PCD's binary_compressed data (src/io/point_io_pcd.cpp only).
find_path(LZF_INCLUDE_DIR lzf.h PATH_SUFFIXES liblzf REQUIRED)
find_library(LZF_LIBRARY lzf REQUIRED)
target_link_libraries(geograd_core PRIVATE ${LZF_LIBRARY})
set_property(SOURCE src/io/point_io_pcd.cpp APPEND PROPERTY INCLUDE_DIRECTORIES ${LZF_INCLUDE_DIR})
foreach(dir IN ITEMS ${FLANN_INCLUDE_DIR} ${LZ4_INCLUDE_DIR})
  if(NOT dir IN_LIST CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES)  # -I/usr/include breaks #include_next
    set_property(SOURCE src/points/knn_kdtree.cpp APPEND PROPERTY INCLUDE_DIRECTORIES ${dir})
  endif()
endforeach()

if(GEOGRAD_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(GEOGRAD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(tests/consumer)  # CMake-script tests: no test executable of their own
  # The fuzz/ harnesses keep building and run: their own clang tree, 3 s each.
  find_program(GEOGRAD_FUZZ_CXX clang++-14)
  if(GEOGRAD_FUZZ_CXX)
    add_test(NAME fuzz.harnesses COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh all 3)
    set_tests_properties(fuzz.harnesses PROPERTIES LABELS fuzz TIMEOUT 900
      ENVIRONMENT "FUZZ_BUILD_DIR=${PROJECT_BINARY_DIR}/fuzz;FUZZ_CXX=${GEOGRAD_FUZZ_CXX}")
  endif()
endif()
if(GEOGRAD_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(GEOGRAD_INSTALL)
  include(cmake/geograd_install.cmake)
endif()
