# Robustness: regression tests for what the fuzzers found, bad input through the library,
# determinism of the command line, and the sanitizer build of the whole suite.
#
# Labels: `no_sanitize` marks tests that the sanitized sub-build skips (this file's
# sanitized_suite itself, and anything too slow under ASan: give it that label).

add_executable(pathdeform_robustness_tests test_robustness.cpp)
target_link_libraries(pathdeform_robustness_tests PRIVATE pathdeform_io pathdeform_app
  GTest::gtest_main)
target_compile_options(pathdeform_robustness_tests PRIVATE ${PATHDEFORM_WARNINGS})
target_compile_definitions(pathdeform_robustness_tests PRIVATE
  PATHDEFORM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  PATHDEFORM_FUZZ_CORPUS="${CMAKE_SOURCE_DIR}/fuzz/corpus")
gtest_discover_tests(pathdeform_robustness_tests DISCOVERY_TIMEOUT 120
  PROPERTIES LABELS robustness TIMEOUT 300)

# The same inputs give bit-identical result.json / trace.json (timing fields aside).
add_test(NAME determinism COMMAND ${CMAKE_COMMAND}
  -DPATHDEFORM=$<TARGET_FILE:pathdeform_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/determinism
  -DSOURCE=${CMAKE_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/determinism.cmake)
set_tests_properties(determinism PROPERTIES LABELS robustness TIMEOUT 600)

# The whole suite again under AddressSanitizer + UndefinedBehaviorSanitizer (clang-14), then
# each fuzzer for 40,000 seeded runs on its committed corpus. Skipped (exit 77) without clang-14;
# not added inside the sanitized build itself (no recursion) or when this build is already
# sanitized.
if(NOT PATHDEFORM_SANITIZE AND NOT PATHDEFORM_IN_SANITIZED_SUITE)
  set(PATHDEFORM_SANITIZED_FUZZ_SECONDS 90 CACHE STRING
    "sanitized_suite: the most seconds each fuzzer's 40,000 seeded runs may take")
  add_test(NAME sanitized_suite COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/sanitized_suite.sh
    ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/sanitize ${PATHDEFORM_SANITIZED_FUZZ_SECONDS})
  set_tests_properties(sanitized_suite PROPERTIES LABELS "no_sanitize;sanitize" RUN_SERIAL TRUE
    TIMEOUT 2400 SKIP_RETURN_CODE 77)
endif()

# The fuzz targets replayed without libFuzzer, in every build: their committed seed corpora
# and the inputs that once crashed them (regressions/<target>/, one file per bug).
# clang's header-only FuzzedDataProvider, named by its full path (adding clang's include
# directory to a gcc build would bring clang's own stddef.h along).
find_file(PATHDEFORM_FUZZED_DATA_PROVIDER fuzzer/FuzzedDataProvider.h
  PATHS /usr/lib/llvm-14/lib/clang/14.0.6/include /usr/lib/llvm-15/lib/clang/15.0.7/include
  DOC "FuzzedDataProvider.h, for replaying fuzz_deformer without libFuzzer")
set(replay_targets fuzz_scenario fuzz_map)
if(PATHDEFORM_FUZZED_DATA_PROVIDER)
  list(APPEND replay_targets fuzz_deformer)
endif()
foreach(target IN LISTS replay_targets)
  add_executable(replay_${target} ${CMAKE_SOURCE_DIR}/fuzz/${target}.cpp
    ${CMAKE_SOURCE_DIR}/fuzz/replay_main.cpp)
  target_link_libraries(replay_${target} PRIVATE pathdeform_io)
  target_compile_options(replay_${target} PRIVATE ${PATHDEFORM_WARNINGS})
  if(target STREQUAL "fuzz_deformer")
    target_compile_definitions(replay_${target} PRIVATE
      PATHDEFORM_FUZZED_DATA_PROVIDER="${PATHDEFORM_FUZZED_DATA_PROVIDER}")
  endif()
  set(inputs ${CMAKE_SOURCE_DIR}/fuzz/corpus/${target})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  endif()
  add_test(NAME replay_${target} COMMAND replay_${target} ${inputs})
  set_tests_properties(replay_${target} PROPERTIES LABELS robustness TIMEOUT 300)
endforeach()

# The adversarial generator (test_adversarial.cpp, docs/reliability.md): well-formed but
# extreme scenarios through the real command line, each success re-checked by the independent
# checker with the motion between configurations bounded. `adversarial_corpus` replays the
# committed corpus (the issue's classes and the reproducers found); `adversarial_generated`
# runs PATHDEFORM_ADVERSARIAL_CASES seeded scenarios (the environment variable of the same
# name overrides it at run time). Both are too slow under the sanitizers: no_sanitize.
set(PATHDEFORM_ADVERSARIAL_CASES 200 CACHE STRING
  "adversarial_generated: number of generated scenarios (about 0.55 s each in Release)")
add_executable(pathdeform_adversarial_tests test_adversarial.cpp)
target_link_libraries(pathdeform_adversarial_tests PRIVATE pathdeform_io pathdeform_check
  GTest::gtest_main)
target_compile_options(pathdeform_adversarial_tests PRIVATE ${PATHDEFORM_WARNINGS})
target_compile_definitions(pathdeform_adversarial_tests PRIVATE
  PATHDEFORM_CLI="$<TARGET_FILE:pathdeform_cli>"
  PATHDEFORM_ADVERSARIAL_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/adversarial_corpus"
  PATHDEFORM_ADVERSARIAL_FAILURES="${CMAKE_CURRENT_BINARY_DIR}/adversarial_failures"
  PATHDEFORM_ADVERSARIAL_DEFAULT_CASES=${PATHDEFORM_ADVERSARIAL_CASES})
add_dependencies(pathdeform_adversarial_tests pathdeform_cli)
add_test(NAME adversarial_corpus COMMAND pathdeform_adversarial_tests
  --gtest_filter=Adversarial.Corpus:Adversarial.SpecialFiles)
add_test(NAME adversarial_generated COMMAND pathdeform_adversarial_tests
  --gtest_filter=Adversarial.Generated)
set_tests_properties(adversarial_corpus adversarial_generated PROPERTIES
  LABELS "robustness;adversarial;no_sanitize" TIMEOUT 1800)
