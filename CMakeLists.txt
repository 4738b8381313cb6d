# flapbody: flight dynamics of flapping wings on Simbody.
# Layers (one folder each, dependencies one way):
#   apps -> averaging / periodic -> plugin -> Simbody
# The averaging core (averaging/core) depends on Eigen only.
cmake_minimum_required(VERSION 3.16)
project(flapbody VERSION 0.1.0 LANGUAGES CXX)

# docs/theory/SIMBODY_ON_DEBIAN.md item 2: Simbody 3.7 headers do not compile as C++20 with GCC 12.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FLAPBODY_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FLAPBODY_BUILD_BENCH "Build the Google Benchmark programs" ON)
# Reliability builds, each in its own build folder (docs/FUZZING.md); both default OFF.
option(FLAPBODY_FUZZ "Build the libFuzzer targets of fuzz/ (clang; ASan + UBSan everywhere)" OFF)
# The Python package (python/): on when pybind11 and Debian's python3 are found. The interpreter
# is /usr/bin/python3 unless Python_EXECUTABLE is given: another python3 may come first on PATH
# and lack numpy, and the module must be built for the interpreter that runs the tests.
option(FLAPBODY_BUILD_PYTHON "Build the Python module flapbody (python/; needs pybind11-dev)" ON)
option(FLAPBODY_SANITIZE
       "ASan + UBSan build of the plugin, averaging and periodic tests only (no bench, apps tests)"
       OFF)

# docs/theory/SIMBODY_ON_DEBIAN.md item 1: Debian's libSimTK*.so were built without NDEBUG and a
# Simbody State changes layout with NDEBUG. Strip -DNDEBUG from every optimized
# configuration; keep Eigen's asserts out of optimized builds with EIGEN_NO_DEBUG.
foreach(cfg RELEASE RELWITHDEBINFO MINSIZEREL)
  string(REPLACE "-DNDEBUG" "" CMAKE_CXX_FLAGS_${cfg} "${CMAKE_CXX_FLAGS_${cfg}}")
endforeach()

include(cmake/sanitizers.cmake)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Simbody REQUIRED CONFIG)
# docs/theory/SIMBODY_ON_DEBIAN.md item 4: Debian's urdfdom ships no version file.
find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost REQUIRED)            # header-only (Boost.Math quadrature in tests)

# Common compile settings for every flapbody target (and, through the exported
# INTERFACE, for every consumer of the installed package).
add_library(flapbody_options INTERFACE)
add_library(flapbody::options ALIAS flapbody_options)
target_compile_options(flapbody_options INTERFACE -UNDEBUG)
target_compile_definitions(flapbody_options INTERFACE
  $<$<NOT:$<CONFIG:Debug>>:EIGEN_NO_DEBUG>)
target_compile_features(flapbody_options INTERFACE cxx_std_17)
set_target_properties(flapbody_options PROPERTIES EXPORT_NAME options)

add_subdirectory(linalg)
add_subdirectory(plugin)
add_subdirectory(averaging)
add_subdirectory(periodic)
add_subdirectory(apps)

# The whole library as one target: flapbody::flapbody after find_package(flapbody)
# (docs/LIBRARY.md). Installed headers are included with their prefix, <flapbody/plugin/...>.
add_library(flapbody_library INTERFACE)
add_library(flapbody::flapbody ALIAS flapbody_library)
set_target_properties(flapbody_library PROPERTIES EXPORT_NAME flapbody)
foreach(part flapbody_linalg flapbody_plugin flapbody_averaging_core flapbody_averaging_adapter
             flapbody_periodic_core flapbody_periodic_adapter)
  if(TARGET ${part})
    target_link_libraries(flapbody_library INTERFACE ${part})
  endif()
endforeach()
target_include_directories(flapbody_library INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(TARGETS flapbody_library EXPORT flapbodyTargets)

if(FLAPBODY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FLAPBODY_BUILD_PYTHON AND NOT FLAPBODY_SANITIZE AND NOT FLAPBODY_FUZZ)
  include(cmake/python.cmake)  # after enable_testing(): it registers the Python tests
endif()
if(FLAPBODY_BUILD_BENCH AND NOT FLAPBODY_SANITIZE AND NOT FLAPBODY_FUZZ)
  add_subdirectory(bench)
endif()
if(FLAPBODY_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---- install and export: find_package(flapbody) ----
install(TARGETS flapbody_options EXPORT flapbodyTargets)
install(EXPORT flapbodyTargets NAMESPACE flapbody::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flapbody)
configure_package_config_file(cmake/flapbodyConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/flapbodyConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flapbody)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/flapbodyConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/flapbodyConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/flapbodyConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flapbody)
install(DIRECTORY urdf/ DESTINATION ${CMAKE_INSTALL_DATADIR}/flapbody/urdf)
# Beside the installed binary, where `flapbody report` and `flapbody view` look for them.
install(FILES scripts/report_figures.py scripts/view_animation.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/flapbody)
