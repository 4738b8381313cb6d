# libFuzzer targets (docs/FUZZING.md), built only with FLAPBODY_FUZZ=ON; the sanitizer and
# coverage flags of every target in this build come from cmake/sanitizers.cmake.
foreach(name fuzz_model_loader fuzz_morphology)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE flapbody_plugin)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
