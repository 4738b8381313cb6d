# Sanitizer flags of the two reliability builds (docs/FUZZING.md). Included by the top-level
# CMakeLists before any target exists, so that every flapbody library and executable of such a
# build folder is instrumented alike: ASan's and UBSan's checks only see code compiled with them,
# and a library without -fsanitize=fuzzer-no-link would give libFuzzer no coverage of the plugin.
# Debian's Simbody, urdfdom and tinyxml2 stay uninstrumented (GCC-built shared libraries).
if(FLAPBODY_FUZZ AND FLAPBODY_SANITIZE)
  message(FATAL_ERROR "FLAPBODY_FUZZ and FLAPBODY_SANITIZE need separate build folders")
endif()

set(FLAPBODY_SANITIZER_FLAGS
    -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

if(FLAPBODY_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FLAPBODY_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # fuzzer-no-link: coverage instrumentation without libFuzzer's main(); only the fuzz targets
  # link -fsanitize=fuzzer (fuzz/CMakeLists.txt).
  add_compile_options(${FLAPBODY_SANITIZER_FLAGS} -fsanitize=fuzzer-no-link)
  add_link_options(-fsanitize=address,undefined)
elseif(FLAPBODY_SANITIZE)
  add_compile_options(${FLAPBODY_SANITIZER_FLAGS})
  add_link_options(-fsanitize=address,undefined)
endif()
