# mkmedium's command line: exit codes, one-line errors, nothing written on bad input, and what it
# writes read back by the solver library.
if(NOT TARGET mkmedium OR NOT TARGET poresph::solver)
  return()
endif()
find_package(TIFF REQUIRED)  # the TIFF inputs are written by the test with libtiff
add_executable(test_mkmedium_cli test_mkmedium_cli.cpp)
target_include_directories(test_mkmedium_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests/geom)  # write_test_tiff.hpp
target_link_libraries(test_mkmedium_cli PRIVATE poresph::solver poresph::medium nlohmann_json::nlohmann_json
  TIFF::TIFF GTest::gtest GTest::gtest_main)
target_compile_definitions(test_mkmedium_cli PRIVATE
  MKMEDIUM_EXE="$<TARGET_FILE:mkmedium>"
  CLI_TMPDIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
add_dependencies(test_mkmedium_cli mkmedium)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
gtest_discover_tests(test_mkmedium_cli DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli_geom)
