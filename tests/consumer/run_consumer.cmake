# cmake -P script behind the consumer.* tests (see CMakeLists.txt here): configures,
# builds and runs examples/consumer in WORK_DIR/MODE, then checks what it printed
# against the values worked out by hand in its main.cpp. Stops with an error (a
# non-zero exit, so a failed test) at the first step that goes wrong.
foreach(var SOURCE_DIR BUILD_DIR WORK_DIR GENERATOR BUILD_TYPE MODE)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_consumer.cmake: -D${var}=... is required")
  endif()
endforeach()

function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer (${MODE}): ${what} failed (${rc})\n${out}\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

set(dir ${WORK_DIR}/${MODE})
file(REMOVE_RECURSE ${dir})
string(TOUPPER "${BUILD_TYPE}" build_type_upper)
set(config -G ${GENERATOR} -DCMAKE_BUILD_TYPE=${BUILD_TYPE} "-DCMAKE_CXX_FLAGS_${build_type_upper}=${CXX_FLAGS}")
if(MODE STREQUAL "find_package")
  run_step("install of ${BUILD_DIR}" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${dir}/prefix)
  list(APPEND config -DCMAKE_PREFIX_PATH=${dir}/prefix)
elseif(MODE STREQUAL "add_subdirectory")
  list(APPEND config -DGEOGRAD_ROOT=${SOURCE_DIR} -DGEOGRAD_SANITIZE=${GEOGRAD_SANITIZE}
       -DGEOGRAD_PORTABLE=${GEOGRAD_PORTABLE})
else()
  message(FATAL_ERROR "run_consumer.cmake: unknown MODE '${MODE}'")
endif()

run_step("configure" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/consumer -B ${dir}/build ${config})
run_step("build" ${CMAKE_COMMAND} --build ${dir}/build)
run_step("run" ${dir}/build/consumer)
string(STRIP "${step_output}" printed)
set(expected "loss=51.5300 dW=[0.0000 0.0000 45.4000 63.6000] db=[0.0000 18.2000]")
if(NOT printed STREQUAL expected)
  message(FATAL_ERROR "consumer (${MODE}) printed\n  ${printed}\nexpected\n  ${expected}")
endif()
message(STATUS "consumer (${MODE}) printed the expected: ${printed}")
