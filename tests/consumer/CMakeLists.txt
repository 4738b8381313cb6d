# A downstream project: find_package(flapbody) against an install tree, built in Release.
# The exported targets must carry -UNDEBUG (docs/theory/SIMBODY_ON_DEBIAN.md item 1); without it
# this program crashes in realizeTopology() because Simbody's State changes layout with NDEBUG.
cmake_minimum_required(VERSION 3.16)
project(flapbody_consumer LANGUAGES CXX)
find_package(flapbody REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE flapbody::plugin)
