# Builds examples/consumer against this geograd in both supported ways and runs it:
#   consumer.find_package      installs the current build tree into a temporary
#                              prefix, then find_package(geograd CONFIG)
#   consumer.add_subdirectory  builds geograd from this source tree inside the
#                              consumer (quick through ccache: same flags as here)
# Each passes only if every step succeeds and the consumer prints the numbers
# worked out in its main.cpp (checked by run_consumer.cmake).
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type_upper)
set(consumer_args
  -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -DBUILD_DIR=${PROJECT_BINARY_DIR}
  -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}
  -DGENERATOR=${CMAKE_GENERATOR}
  -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
  "-DCXX_FLAGS=${CMAKE_CXX_FLAGS_${build_type_upper}}"
  -DGEOGRAD_SANITIZE=${GEOGRAD_SANITIZE}
  -DGEOGRAD_PORTABLE=${GEOGRAD_PORTABLE})
set(consumer_script ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)

set(modes add_subdirectory)
if(GEOGRAD_INSTALL)
  list(APPEND modes find_package)
endif()
foreach(mode IN LISTS modes)
  add_test(NAME consumer.${mode} COMMAND ${CMAKE_COMMAND} ${consumer_args} -DMODE=${mode} -P ${consumer_script})
  set_tests_properties(consumer.${mode} PROPERTIES
    LABELS consumer TIMEOUT 900)
endforeach()
