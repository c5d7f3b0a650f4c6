# A minimal project using geograd, in either of the two supported ways:
#   installed:   cmake -S . -B build -DCMAKE_PREFIX_PATH=<geograd install prefix>
#   source tree: cmake -S . -B build -DGEOGRAD_ROOT=<geograd checkout>
cmake_minimum_required(VERSION 3.25)
project(geograd_consumer LANGUAGES CXX)

set(GEOGRAD_ROOT "" CACHE PATH "geograd source tree to build with add_subdirectory (empty: find_package)")
if(GEOGRAD_ROOT)
  add_subdirectory(${GEOGRAD_ROOT} geograd EXCLUDE_FROM_ALL)
else()
  find_package(geograd 0.1 CONFIG REQUIRED)
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE geograd::core)
