# mkmedium: the geometry CLI (docs/GEOMETRY.md).
find_package(ZLIB REQUIRED)  # the PNG preview (zlib1g-dev comes with OpenVDB)
# The options-to-medium step (build.cpp, image_options.cpp), shared with the Python module (tools/python).
add_library(poresph_mkmedium_build STATIC build.cpp image_options.cpp)
target_include_directories(poresph_mkmedium_build PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(poresph_mkmedium_build PUBLIC poresph::geom poresph::medium poresph_cli)
add_executable(mkmedium main.cpp png_writer.cpp)
target_link_libraries(mkmedium PRIVATE poresph_mkmedium_build ZLIB::ZLIB)
install(TARGETS mkmedium RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
