# mkmedium: the geometry CLI (docs/GEOMETRY.md).
find_package(ZLIB REQUIRED)  # the PNG preview (zlib1g-dev comes with OpenVDB)
file(GLOB mkmedium_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(mkmedium ${mkmedium_sources})
target_link_libraries(mkmedium PRIVATE poresph::geom poresph::medium poresph_cli ZLIB::ZLIB)
install(TARGETS mkmedium RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
