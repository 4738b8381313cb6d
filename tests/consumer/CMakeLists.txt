# A downstream project: find_package(flapbody) against an install tree, built in Release, with
# the program of docs/LIBRARY.md (run_consumer.cmake copies it here as main.cpp). The exported
# targets must carry -UNDEBUG (docs/theory/SIMBODY_ON_DEBIAN.md item 1); without it the program
# crashes in realizeTopology() because Simbody's State changes layout with NDEBUG.
cmake_minimum_required(VERSION 3.16)
project(flapbody_consumer LANGUAGES CXX)
find_package(flapbody REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE flapbody::flapbody)
