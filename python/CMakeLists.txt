# python/: the Python package flapbody. The compiled module _flapbody (src/) links the CLI's
# library, so every result is the command's own computation; the pure-Python part
# (flapbody/) is copied next to it, so that PYTHONPATH=<build>/python makes `import flapbody`
# work from the build tree. Tests: python/tests (pytest, registered with ctest).
pybind11_add_module(_flapbody MODULE NO_EXTRAS  # no LTO: the link stays short on 2 cores
  src/module.cpp src/command_runner.cpp src/json_to_python.cpp src/simulation_arrays.cpp
  src/generate.cpp src/sweep_points.cpp)
target_link_libraries(_flapbody PRIVATE flapbody_cli)
target_include_directories(_flapbody PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
set(FLAPBODY_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR}/flapbody)
set_target_properties(_flapbody PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${FLAPBODY_PYTHON_DIR})

file(GLOB FLAPBODY_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/flapbody/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/flapbody/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/flapbody/py.typed)
set(FLAPBODY_PY_COPIES)
foreach(f ${FLAPBODY_PY_FILES})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${FLAPBODY_PYTHON_DIR}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${FLAPBODY_PYTHON_DIR}/${name}
                     DEPENDS ${f})
  list(APPEND FLAPBODY_PY_COPIES ${FLAPBODY_PYTHON_DIR}/${name})
endforeach()
add_custom_target(flapbody_python ALL DEPENDS ${FLAPBODY_PY_COPIES} _flapbody)

if(FLAPBODY_BUILD_TESTS)
  add_test(NAME python.pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.pytest PROPERTIES TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};FLAPBODY_EXE=$<TARGET_FILE:flapbody>;MPLBACKEND=Agg")
endif()
