# sphdiff: tortuosity of a medium.vdb by pore-scale SPH (docs/SPHDIFF.md).
# Everything but main() is a library, shared with the Python module (tools/python): the same
# analysis settings from a medium and the same report.
file(GLOB sphdiff_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM sphdiff_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(poresph_sphdiff_run STATIC ${sphdiff_sources})
target_include_directories(poresph_sphdiff_run PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(poresph_sphdiff_run PUBLIC poresph::solver poresph_cli)
add_executable(sphdiff main.cpp)
target_link_libraries(sphdiff PRIVATE poresph_sphdiff_run)
install(TARGETS sphdiff RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
