# Thin command-line layers over the libraries.
add_library(poresph_cli INTERFACE)
target_include_directories(poresph_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(poresph_cli INTERFACE CLI11::CLI11 nlohmann_json::nlohmann_json)

foreach(tool sphdiff mkmedium bench python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${tool}/CMakeLists.txt)
    add_subdirectory(${tool})
  endif()
endforeach()
