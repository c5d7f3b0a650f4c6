# libFuzzer harnesses of the file readers, one executable per format
# (scripts/fuzz.sh builds and runs them). A GEOGRAD_FUZZ=ON tree builds only
# these: the io sources they call, with a few tensor and core files, compiled
# with clang's fuzzer, address and undefined-behaviour instrumentation.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "GEOGRAD_FUZZ needs clang's libFuzzer: configure with -DCMAKE_CXX_COMPILER=clang++-14")
endif()
find_package(nlohmann_json 3.10 REQUIRED)

set(sanitizers address,undefined)
# Sections per function: checkpoint.cpp's model loading (nn::Module) is never
# called here, so lld's --gc-sections drops it instead of the engine being linked
# in (GNU ld keeps the sections that the coverage tables point to).
set(compile_flags -O1 -g -fsanitize=fuzzer-no-link,${sanitizers} -fno-sanitize-recover=all -fno-omit-frame-pointer
                  -ffunction-sections -fdata-sections)
add_library(geograd_fuzz_io STATIC
  ../src/io/mesh_io.cpp ../src/io/mesh_io_inspect.cpp ../src/io/mesh_io_obj.cpp ../src/io/mesh_io_off.cpp
  ../src/io/mesh_io_ply.cpp ../src/io/mesh_io_stl.cpp ../src/io/point_io.cpp ../src/io/point_io_xyz.cpp ../src/io/point_io_pcd.cpp
  ../src/io/labels.cpp ../src/io/safetensors.cpp ../src/io/checkpoint.cpp ../src/io/atomic_file.cpp
  ../src/tensor/tensor.cpp ../src/tensor/allocator.cpp ../src/core/random.cpp)
target_include_directories(geograd_fuzz_io PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_options(geograd_fuzz_io PUBLIC ${compile_flags} -Wall -Wextra -Wno-unused-parameter)
find_path(LZF_INCLUDE_DIR lzf.h PATH_SUFFIXES liblzf REQUIRED)
find_library(LZF_LIBRARY lzf REQUIRED)
target_include_directories(geograd_fuzz_io PRIVATE ${LZF_INCLUDE_DIR})
target_link_libraries(geograd_fuzz_io PRIVATE nlohmann_json::nlohmann_json ${LZF_LIBRARY})
target_link_options(geograd_fuzz_io INTERFACE -fsanitize=fuzzer,${sanitizers} -fuse-ld=lld -Wl,--gc-sections)

set(GEOGRAD_FUZZ_TARGETS obj off ply stl xyz pcd labels safetensors checkpoint)
foreach(name IN LISTS GEOGRAD_FUZZ_TARGETS)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE geograd_fuzz_io)
endforeach()
