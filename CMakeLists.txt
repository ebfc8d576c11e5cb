cmake_minimum_required(VERSION 3.20)
project(poresph VERSION 0.2.0 DESCRIPTION "Pore-scale SPH diffusive tortuosity" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(PORESPH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PORESPH_BUILD_BENCHMARKS "Build the benchmarks" ON)
set(PORESPH_WITH_PYTHON AUTO CACHE STRING "The Python module (tools/python): AUTO (when pybind11 and NumPy are found), ON, OFF")
set_property(CACHE PORESPH_WITH_PYTHON PROPERTY STRINGS AUTO ON OFF)
option(PORESPH_NATIVE "Compile for this machine's CPU (-march=native)" OFF)
if(PORESPH_NATIVE)
  add_compile_options(-march=native)
endif()

# Debian installs FindOpenVDB.cmake outside CMake's default module path.
list(APPEND CMAKE_MODULE_PATH /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

include(GNUInstallDirs)
# Installed tools find the installed poresph libraries wherever the prefix is.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/poresph/version.hpp @ONLY)

add_subdirectory(medium)
add_subdirectory(solver)
add_subdirectory(geom)
add_subdirectory(tools)
add_subdirectory(examples)
if(PORESPH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# Package config so that another project can find_package(poresph) and link poresph::solver.
include(CMakePackageConfigHelpers)
install(EXPORT poresphTargets NAMESPACE poresph:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/poresph)
configure_package_config_file(cmake/poresphConfig.cmake.in ${PROJECT_BINARY_DIR}/poresphConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/poresph)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/poresphConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/poresphConfig.cmake ${PROJECT_BINARY_DIR}/poresphConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/poresph)
install(FILES ${PROJECT_BINARY_DIR}/include/poresph/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/poresph)
