# One test executable per module folder (tests/<module>/*.cpp), found by glob
# so adding a test file needs no edit here. ctest discovers the individual tests.
find_package(GTest REQUIRED)
include(GoogleTest)

set(GEOGRAD_TEST_DATA "${CMAKE_CURRENT_SOURCE_DIR}/data")
set(GEOGRAD_REPO_DATA "${PROJECT_SOURCE_DIR}/data")
get_filename_component(GEOGRAD_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

file(GLOB test_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_dirs})
  if(NOT IS_DIRECTORY ${dir})
    continue()
  endif()
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(NOT sources)
    continue()
  endif()
  get_filename_component(module ${dir} NAME)
  set(target geograd_${module}_tests)
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE geograd::core GTest::gtest GTest::gtest_main geograd_build_flags)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    GEOGRAD_TEST_DATA="${GEOGRAD_TEST_DATA}"
    GEOGRAD_REPO_DATA="${GEOGRAD_REPO_DATA}"
    GEOGRAD_SHARED_DATA="${GEOGRAD_SHARED_DATA}"
    GEOGRAD_BINARY_DIR="${PROJECT_BINARY_DIR}")
  target_precompile_headers(${target} PRIVATE <vector> <string> <gtest/gtest.h>)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${module})
endforeach()

# The CLI tests run the `geograd` binary.
if(TARGET geograd AND TARGET geograd_io_tests)
  add_dependencies(geograd_io_tests geograd)
endif()

# The README's op tables are generated from the op headers; a new op without its
# row (or a changed shape comment) fails here.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME docs.op_table_is_current
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/list_ops.py --check ${PROJECT_SOURCE_DIR}/README.md
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs.op_table_is_current PROPERTIES LABELS docs)
  # The accuracy-table script of docs/results.md on made-up runs.
  add_test(NAME scripts.accuracy_table COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/accuracy_table_test.py)
  set_tests_properties(scripts.accuracy_table PROPERTIES LABELS docs)
  # The accuracy jobs' runner, with a stand-in for the geograd binary.
  add_test(NAME scripts.accuracy_runs COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/accuracy_runs_test.py)
  set_tests_properties(scripts.accuracy_runs PROPERTIES LABELS docs)
  # The layer rule of the README's Layout section over include/ and src/, and the
  # checker itself on made-up trees.
  add_test(NAME scripts.layer_rule COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_layers.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(scripts.layer_rule PROPERTIES LABELS docs)
  add_test(NAME scripts.check_layers COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_layers_test.py)
  set_tests_properties(scripts.check_layers PROPERTIES LABELS docs)
endif()
