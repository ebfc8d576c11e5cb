# One GoogleTest executable per test file; ctest runs them all.
include(GoogleTest)

function(poresph_add_tests dir)
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  foreach(src ${test_sources})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
    if(dir STREQUAL "solver")  # the solver suites also drive internal classes (solver/src) directly
      target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/solver/src)
      target_link_libraries(${name} PRIVATE OpenMP::OpenMP_CXX)
    endif()
    target_compile_definitions(${name} PRIVATE
      PORESPH_TEST_TMPDIR="${CMAKE_CURRENT_BINARY_DIR}/tmp"
      PORESPH_TOOLS_DIR="${PROJECT_BINARY_DIR}/tools")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${dir})
  endforeach()
endfunction()

file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
poresph_add_tests(medium poresph::medium OpenVDB::openvdb)
poresph_add_tests(solver poresph::solver Eigen3::Eigen GSL::gsl)
find_package(TIFF REQUIRED)  # the geom suites write their TIFF inputs with libtiff
find_package(CGAL REQUIRED)  # the plate cut cells are checked against CGAL's exact kernel
poresph_add_tests(geom poresph::geom poresph::solver OpenVDB::openvdb TIFF::TIFF Eigen3::Eigen CGAL::CGAL)
# Command-line suites drive the built tools; each folder has its own CMakeLists.txt.
foreach(dir cli cli_geom install petsc python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
