# sphdiff: tortuosity of a medium.vdb by pore-scale SPH (docs/SPHDIFF.md).
# Everything but main() and the engine choice is a library, shared with the Python module (tools/python): the same
# analysis settings from a medium and the same report.
file(GLOB sphdiff_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM sphdiff_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/engine.cpp)
add_library(poresph_sphdiff_run STATIC ${sphdiff_sources})
target_include_directories(poresph_sphdiff_run PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(poresph_sphdiff_run PUBLIC poresph::solver poresph_cli)
add_executable(sphdiff main.cpp engine.cpp)
target_link_libraries(sphdiff PRIVATE poresph_sphdiff_run)
if(PORESPH_WITH_PETSC)  # --engine petsc (engine.cpp)
  target_link_libraries(sphdiff PRIVATE poresph::petsc)
  target_compile_definitions(sphdiff PRIVATE PORESPH_WITH_PETSC)
endif()
install(TARGETS sphdiff RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
