# libFuzzer targets (clang only; -DPATHDEFORM_BUILD_FUZZERS=ON). Run them with fuzz/run.sh.
#   fuzz_scenario: bytes -> io::parseScenario (only io::ScenarioError may leave it)
#   fuzz_map:      bytes -> a map YAML + its image in a scratch directory -> io::loadMap
#   fuzz_deformer: bytes -> model, bodies, settings, path, points -> Deformer::deform
# The top-level CMakeLists adds -fsanitize=fuzzer-no-link to every target when this is on,
# so the libraries report coverage too; only the fuzz targets link libFuzzer's main.

function(pathdeform_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE ${PATHDEFORM_WARNINGS} -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

pathdeform_add_fuzzer(fuzz_scenario pathdeform_io)
pathdeform_add_fuzzer(fuzz_map pathdeform_io)
pathdeform_add_fuzzer(fuzz_deformer pathdeform)
