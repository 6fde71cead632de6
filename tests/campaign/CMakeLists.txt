# The independent checker and the randomized campaign (issue 6).

add_executable(pathdeform_check_tests test_checker.cpp)
target_link_libraries(pathdeform_check_tests PRIVATE pathdeform_check GTest::gtest_main)
target_compile_options(pathdeform_check_tests PRIVATE ${PATHDEFORM_WARNINGS})
gtest_discover_tests(pathdeform_check_tests DISCOVERY_TIMEOUT 60)

add_executable(pathdeform_campaign_tests test_campaign.cpp)
target_link_libraries(pathdeform_campaign_tests PRIVATE pathdeform_campaign GTest::gtest_main)
target_compile_options(pathdeform_campaign_tests PRIVATE ${PATHDEFORM_WARNINGS})
gtest_discover_tests(pathdeform_campaign_tests DISCOVERY_TIMEOUT 60)

# Real-map closed-loop cases (issue 12) on the shared maps (../shared/data/maps beside the
# checkout): the generator's rules, the checker and the map walls, a small campaign.
add_executable(pathdeform_campaign_real_map_tests test_campaign_real_map.cpp)
target_link_libraries(pathdeform_campaign_real_map_tests PRIVATE pathdeform_campaign GTest::gtest_main)
target_compile_options(pathdeform_campaign_real_map_tests PRIVATE ${PATHDEFORM_WARNINGS})
target_compile_definitions(pathdeform_campaign_real_map_tests PRIVATE
  PATHDEFORM_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared")
gtest_discover_tests(pathdeform_campaign_real_map_tests DISCOVERY_TIMEOUT 60)

# BARN (issue 13): the shared worlds' tasks, the score, three worlds closed loop without a map.
add_executable(pathdeform_barn_tests test_barn.cpp)
target_link_libraries(pathdeform_barn_tests PRIVATE pathdeform_campaign GTest::gtest_main)
target_compile_options(pathdeform_barn_tests PRIVATE ${PATHDEFORM_WARNINGS})
target_compile_definitions(pathdeform_barn_tests PRIVATE
  PATHDEFORM_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared")
gtest_discover_tests(pathdeform_barn_tests DISCOVERY_TIMEOUT 60)

# `pathdeform barn` on the command line: bad input exits 2; two worlds give barn.json, the
# figure and scenario files that reproduce with `pathdeform simulate`.
add_test(NAME barn_cli COMMAND ${CMAKE_COMMAND}
  -DPATHDEFORM=$<TARGET_FILE:pathdeform_cli> -DBARN=${CMAKE_SOURCE_DIR}/../shared/data/barn
  -DWORK=${CMAKE_CURRENT_BINARY_DIR}/barn_cli
  -P ${CMAKE_CURRENT_SOURCE_DIR}/barn_cli.cmake)
set_tests_properties(barn_cli PROPERTIES TIMEOUT 300)

# The command line: bad options exit 2, a tiny campaign exits 0 and writes campaign.json.
add_test(NAME campaign_cli COMMAND ${CMAKE_COMMAND}
  -DPATHDEFORM=$<TARGET_FILE:pathdeform_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/campaign_cli
  -P ${CMAKE_CURRENT_SOURCE_DIR}/campaign_cli.cmake)

# Real maps on the command line: bad map options exit 2, the exit code follows campaign.json,
# every failure file reproduces with `pathdeform simulate` (3 real-map runs).
add_test(NAME campaign_real_map_cli COMMAND ${CMAKE_COMMAND}
  -DPATHDEFORM=$<TARGET_FILE:pathdeform_cli> -DMAPS=${CMAKE_SOURCE_DIR}/../shared/data/maps
  -DWORK=${CMAKE_CURRENT_BINARY_DIR}/campaign_real_map_cli
  -P ${CMAKE_CURRENT_SOURCE_DIR}/campaign_real_map_cli.cmake)
set_tests_properties(campaign_real_map_cli PROPERTIES TIMEOUT 300)

# The CI campaign: 1,000 scenarios per model, fixed seed, one in ten a closed-loop run on a real
# map (300 in all, issue 12); fails (exit 1) on any false success, invariant violation or
# closed-loop collision (docs/reliability.md).
add_test(NAME campaign_ci COMMAND pathdeform_cli campaign --model unicycle,trailer,car
  --count 1000 --seed 1 --maps ${CMAKE_SOURCE_DIR}/../shared/data/maps --real-map-every 10
  --out ${CMAKE_CURRENT_BINARY_DIR}/campaign_ci --quiet)
# Under the sanitizers the 3,000-case campaign would take most of the CI budget; the
# sanitized suite runs the campaign gtests (a few hundred cases) instead.
set_tests_properties(campaign_ci PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE LABELS no_sanitize)
# The articulated vehicles of issue 16 (a car towing a trailer, a unicycle towing two): 100
# cases each (deformations and corridor runs; they have no real-map robot yet), the same
# rules. Their cases cost more to draw (long vehicles, checked every 1 cm of motion).
add_test(NAME campaign_ci_articulated COMMAND pathdeform_cli campaign
  --model car_trailer,two_trailers --count 100 --seed 1
  --out ${CMAKE_CURRENT_BINARY_DIR}/campaign_ci_articulated --quiet)
set_tests_properties(campaign_ci_articulated PROPERTIES TIMEOUT 600 LABELS no_sanitize)

# The Dask driver tools/dask_campaign.py (issue 18), run by Debian's python3 with
# python3-distributed (debian-packages.txt); exit 77 (skipped) when it cannot import Dask.
# local: a LocalCluster of 2 workers; scheduler_file: a scheduler and 2 workers the test starts;
# failing_shard: a retried shard and a shard reported by name. A few seconds each.
if(EXISTS /usr/bin/python3)
  foreach(_case local scheduler_file failing_shard)
    add_test(NAME dask_campaign_${_case} COMMAND /usr/bin/python3
      ${CMAKE_CURRENT_SOURCE_DIR}/test_dask_campaign.py ${_case}
      --pathdeform $<TARGET_FILE:pathdeform_cli> --source ${CMAKE_SOURCE_DIR}
      --work ${CMAKE_CURRENT_BINARY_DIR}/dask_${_case})
    set_tests_properties(dask_campaign_${_case} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
      LABELS no_sanitize)
  endforeach()
endif()
