# sphdiff: tortuosity of a medium.vdb by pore-scale SPH (docs/SPHDIFF.md).
file(GLOB sphdiff_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(sphdiff ${sphdiff_sources})
target_link_libraries(sphdiff PRIVATE poresph::solver poresph_cli)
if(PORESPH_WITH_PETSC)  # --engine petsc (engine.cpp)
  target_link_libraries(sphdiff PRIVATE poresph::petsc)
  target_compile_definitions(sphdiff PRIVATE PORESPH_WITH_PETSC)
endif()
install(TARGETS sphdiff RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
