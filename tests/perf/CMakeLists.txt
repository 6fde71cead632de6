# Performance checks that never assert a time: no allocation in the hot loop, and the
# benchmark program's quick run writing a valid bench.json (docs/performance.md).

# The counting malloc (operator new under the sanitizers) replaces the global one: its own
# executable.
add_executable(pathdeform_perf_tests test_no_allocation.cpp)
target_link_libraries(pathdeform_perf_tests PRIVATE pathdeform GTest::gtest_main)
target_include_directories(pathdeform_perf_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_compile_options(pathdeform_perf_tests PRIVATE ${PATHDEFORM_WARNINGS})
if(NOT PATHDEFORM_SANITIZE)
  target_compile_definitions(pathdeform_perf_tests PRIVATE PATHDEFORM_COUNT_MALLOC)
endif()
gtest_discover_tests(pathdeform_perf_tests DISCOVERY_TIMEOUT 60)

add_test(NAME bench_quick COMMAND ${CMAKE_COMMAND}
  -DPATHDEFORM=$<TARGET_FILE:pathdeform_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/bench_quick
  -P ${CMAKE_CURRENT_SOURCE_DIR}/bench_quick.cmake)
# Timings under the sanitizers mean nothing: the bench runs in the release build only.
set_tests_properties(bench_quick PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE LABELS no_sanitize)
