# Compiler flags. -O3 everywhere (also in Debug-less default builds), -march=native
# unless GEOGRAD_PORTABLE. Sanitizers are a separate configuration (GEOGRAD_SANITIZE).

# Warnings for geograd's own targets: the library (privately) and, through the
# geograd_build_flags target, its tests, apps and benchmarks. Never exported.
set(GEOGRAD_WARNINGS -Wall -Wextra -Wno-unused-parameter -Wno-maybe-uninitialized)
add_library(geograd_build_flags INTERFACE)
target_compile_options(geograd_build_flags INTERFACE ${GEOGRAD_WARNINGS})

set(GEOGRAD_PUBLIC_FLAGS "")
set(GEOGRAD_PUBLIC_LINK_FLAGS "")
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  string(REPLACE "-O2" "-O3" CMAKE_CXX_FLAGS_RELEASE "${CMAKE_CXX_FLAGS_RELEASE}")
endif()
if(NOT GEOGRAD_PORTABLE)
  list(APPEND GEOGRAD_PUBLIC_FLAGS -march=native)
endif()
if(GEOGRAD_SANITIZE)
  # GCC leaves float-cast-overflow (a NaN or out-of-range float cast to an integer) out of "undefined".
  list(APPEND GEOGRAD_PUBLIC_FLAGS -fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer
                                   -fno-sanitize-recover=undefined,float-cast-overflow)
  list(APPEND GEOGRAD_PUBLIC_LINK_FLAGS -fsanitize=address,undefined,float-cast-overflow)
endif()
