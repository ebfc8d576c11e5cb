# CLI tests: each runs the built sphdiff binary on media the test writes itself.
if(NOT TARGET sphdiff)
  return()
endif()
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${cli_tests})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE poresph::solver OpenVDB::openvdb nlohmann_json::nlohmann_json
    GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SPHDIFF_EXE="$<TARGET_FILE:sphdiff>"
    PORESPH_TEST_TMPDIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  add_dependencies(${name} sphdiff)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)
endforeach()
