# bench_pack: timing of the DEM sphere packing (include()d from tools/bench/CMakeLists.txt).
if(PORESPH_BUILD_BENCHMARKS)
  add_executable(bench_pack ${CMAKE_CURRENT_LIST_DIR}/bench_pack.cpp)
  target_link_libraries(bench_pack PRIVATE poresph::geom)
endif()
