# One GoogleTest executable per file. Folders select what a test links:
#   tests/linalg/*.cpp    -> the Eigen-only linear algebra shared by the cores
#   tests/averaging/*.cpp -> the Eigen-only averaging core
#   tests/plugin/*.cpp    -> the Simbody plugin
#   tests/apps/*.cpp      -> plugin + the flapbody command (run through FLAPBODY_EXE)
find_package(GTest REQUIRED)
include(GoogleTest)

function(flapbody_add_tests folder)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  foreach(src ${srcs})
    get_filename_component(name ${src} NAME_WE)
    set(target test_${folder}_${name})
    add_executable(${target} ${src})
    target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main GTest::gmock)
    target_compile_definitions(${target} PRIVATE
      FLAPBODY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      FLAPBODY_EXE="$<TARGET_FILE:flapbody>"
      FLAPBODY_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
    if(FLAPBODY_SANITIZE)
      # Listing the tests at ctest time, not after the link, so that the listing run gets the
      # ASAN_OPTIONS / LSAN_OPTIONS of scripts/run_sanitized_tests.sh as the tests do.
      gtest_discover_tests(${target} TEST_PREFIX "${folder}." DISCOVERY_TIMEOUT 60
                           DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 1800)
      add_dependencies(flapbody_sanitized_tests ${target})
    else()
      gtest_discover_tests(${target} TEST_PREFIX "${folder}." DISCOVERY_TIMEOUT 60
                           PROPERTIES TIMEOUT 600)
    endif()
  endforeach()
endfunction()

if(FLAPBODY_SANITIZE)
  # The sanitized build runs the plugin, the Eigen-only averaging core and the periodic core;
  # this target builds exactly their test executables (scripts/run_sanitized_tests.sh).
  add_custom_target(flapbody_sanitized_tests)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
  flapbody_add_tests(linalg flapbody::linalg)
  flapbody_add_tests(averaging flapbody::averaging_core)
  flapbody_add_tests(plugin flapbody::plugin nlohmann_json::nlohmann_json Boost::headers)
  flapbody_add_tests(periodic flapbody::periodic_core Boost::headers)
  return()
endif()

file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
flapbody_add_tests(linalg flapbody::linalg)
flapbody_add_tests(averaging flapbody::averaging_core)
flapbody_add_tests(plugin flapbody::plugin nlohmann_json::nlohmann_json Boost::headers)
flapbody_add_tests(apps flapbody::plugin nlohmann_json::nlohmann_json)
if(TARGET flapbody_averaging_adapter)
  flapbody_add_tests(adapter flapbody::averaging_adapter nlohmann_json::nlohmann_json)
endif()
if(TARGET flapbody_periodic_core)
  flapbody_add_tests(periodic flapbody::periodic_core Boost::headers)
endif()
if(TARGET flapbody_periodic_adapter)
  # periodic_adapter tests may compare with the averaging (judged against it, not part of it)
  flapbody_add_tests(periodic_adapter flapbody::periodic_adapter flapbody::averaging_adapter
                     nlohmann_json::nlohmann_json)
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/browser/browser_tests.cmake)

# Every repository file, section, equation and item that the code and the docs cite exists
# (scripts/check_doc_citations.py). Debian's interpreter, as for python.pytest
# (cmake/python.cmake): another python3 may come first on PATH.
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the module")
endif()
if(Python_EXECUTABLE)
  add_test(NAME docs.citations
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_doc_citations.py
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs.citations PROPERTIES TIMEOUT 120)
  # The paper's printed eq. 20 against flapbody's smoothed series and the closed forms the docs
  # claim it reproduces (docs/AVERAGING_HAWKMOTH.md).
  add_test(NAME scripts.paper_eq20
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/paper_eq20.py
                   --flapbody $<TARGET_FILE:flapbody> --check
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(scripts.paper_eq20 PROPERTIES TIMEOUT 600)
  # The atlas page (scripts/write_atlas.py) on the hoverfly's two models, against the eq.-19
  # closed form from the morphology file, the commands' own refusals and the Floquet rules.
  add_test(NAME scripts.write_atlas
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/scripts/test_write_atlas.py
                   --flapbody $<TARGET_FILE:flapbody>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(scripts.write_atlas PROPERTIES TIMEOUT 300)
  # Functions under 80 lines in the library and the front end (scripts/long_functions.py, checked
  # first on a file of known function lengths).
  add_test(NAME scripts.long_functions
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/scripts/test_long_functions.py
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(scripts.long_functions PROPERTIES TIMEOUT 120)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/consumer.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/consumer.cmake)
endif()
