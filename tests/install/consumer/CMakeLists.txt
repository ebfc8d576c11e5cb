# A project outside poresph that links the installed solver as a plug-in library.
cmake_minimum_required(VERSION 3.20)
project(poresph_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(poresph REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE poresph::solver)
