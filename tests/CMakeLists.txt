find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
# nanoflann: the oracle of the spatial index (test_potential.cpp)
find_package(nanoflann REQUIRED)
include(GoogleTest)

add_executable(pathdeform_tests
  test_model.cpp
  test_geometry.cpp
  test_path.cpp
  test_potential.cpp
  test_deformer.cpp
  test_prototype.cpp)
target_link_libraries(pathdeform_tests PRIVATE pathdeform GTest::gtest_main rapidcheck nanoflann::nanoflann)
target_include_directories(pathdeform_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# RapidCheck draws from a fixed seed so that every run checks the same cases.
gtest_discover_tests(pathdeform_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "RC_PARAMS=seed=20041201 max_success=200")

if(PATHDEFORM_BUILD_CLI)
  add_executable(pathdeform_io_tests test_scenario.cpp test_scenario_writer.cpp test_result.cpp test_figures.cpp
    test_settings_schema.cpp)
  target_link_libraries(pathdeform_io_tests PRIVATE pathdeform_io pathdeform_render pathdeform_app PkgConfig::CAIRO GTest::gtest_main)
  target_compile_definitions(pathdeform_io_tests PRIVATE
    PATHDEFORM_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared"
    PATHDEFORM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(pathdeform_io_tests DISCOVERY_TIMEOUT 60)

  add_executable(pathdeform_maps_tests test_maps.cpp)
  target_link_libraries(pathdeform_maps_tests PRIVATE pathdeform_io GTest::gtest_main)
  target_compile_definitions(pathdeform_maps_tests PRIVATE PATHDEFORM_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared")
  gtest_discover_tests(pathdeform_maps_tests DISCOVERY_TIMEOUT 60)

  add_executable(pathdeform_planning_tests test_planner.cpp)
  target_link_libraries(pathdeform_planning_tests PRIVATE pathdeform_planning pathdeform_io GTest::gtest_main
    ${OMPL_LIBRARIES})
  # The Dubins tests compare the planner's own Dubins words with OMPL's.
  target_include_directories(pathdeform_planning_tests SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_compile_definitions(pathdeform_planning_tests PRIVATE PATHDEFORM_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared")
  gtest_discover_tests(pathdeform_planning_tests DISCOVERY_TIMEOUT 60)

  add_executable(pathdeform_sim_tests test_sim.cpp)
  target_link_libraries(pathdeform_sim_tests PRIVATE pathdeform_sim GTest::gtest_main)
  target_include_directories(pathdeform_sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(pathdeform_sim_tests DISCOVERY_TIMEOUT 60)

  # The controller; its allocation test replaces malloc, which the sanitizers replace too.
  add_executable(pathdeform_controller_tests test_controller.cpp test_free_space.cpp)
  target_link_libraries(pathdeform_controller_tests PRIVATE pathdeform_sim GTest::gtest_main)
  target_include_directories(pathdeform_controller_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(NOT PATHDEFORM_SANITIZE)
    target_compile_definitions(pathdeform_controller_tests PRIVATE PATHDEFORM_COUNT_MALLOC)
  endif()
  gtest_discover_tests(pathdeform_controller_tests DISCOVERY_TIMEOUT 60)

  # Trailers behind a unicycle or car (issue 16), from the model to the closed loop.
  add_executable(pathdeform_articulated_tests test_articulated.cpp)
  target_link_libraries(pathdeform_articulated_tests PRIVATE pathdeform_app GTest::gtest_main)
  target_include_directories(pathdeform_articulated_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(pathdeform_articulated_tests DISCOVERY_TIMEOUT 60)

  add_executable(pathdeform_app_tests test_app.cpp test_demo_cusps.cpp)
  target_link_libraries(pathdeform_app_tests PRIVATE pathdeform_app GTest::gtest_main)
  target_compile_definitions(pathdeform_app_tests PRIVATE
    PATHDEFORM_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared"
    PATHDEFORM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(pathdeform_app_tests DISCOVERY_TIMEOUT 120)

  # The command line, end to end: demo, bad input exit codes.
  add_test(NAME cli_demo COMMAND pathdeform_cli demo --out ${CMAKE_CURRENT_BINARY_DIR}/cli_demo)
  add_test(NAME cli_help COMMAND pathdeform_cli --help)
  add_test(NAME cli_bad_input COMMAND ${CMAKE_COMMAND}
    -DPATHDEFORM=$<TARGET_FILE:pathdeform_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_bad
    -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR} -DSANITIZED=${PATHDEFORM_SANITIZE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.cmake)
  # The parameter tables of docs/scenario.md and the README are those the settings tables give.
  add_test(NAME settings_tables_current COMMAND pathdeform_settings_tables --check
    ${CMAKE_SOURCE_DIR}/docs/scenario.md ${CMAKE_SOURCE_DIR}/README.md)
  # The README's and the docs' snippets that show what they print, run and compared.
  # With the Python module, the interpreter it is built for also runs the Python snippet.
  set(_docs_python "")
  if(TARGET _pathdeform)
    set(_docs_python_exe ${PATHDEFORM_PYTHON})
    set(_docs_python --pythonpath ${CMAKE_BINARY_DIR}/python)
  else()
    find_program(PATHDEFORM_PYTHON3 NAMES python3 REQUIRED)
    set(_docs_python_exe ${PATHDEFORM_PYTHON3})
  endif()
  add_test(NAME docs_snippets COMMAND ${_docs_python_exe}
    ${CMAKE_CURRENT_SOURCE_DIR}/docs_snippets.py --pathdeform $<TARGET_FILE:pathdeform_cli>
    --source ${CMAKE_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/docs_snippets ${_docs_python})
  # The docs print what the release build (gcc) prints; the sanitized sub-build (clang, no
  # Python module) plans the depot along another path, so it skips this test.
  set_tests_properties(docs_snippets PROPERTIES LABELS no_sanitize)
endif()

if(PATHDEFORM_BUILD_CLI)
  add_subdirectory(campaign)    # the independent checker and the campaign
  add_subdirectory(robustness)  # bad input, determinism, the sanitizer build
  add_subdirectory(perf)        # no allocation in the hot loop, bench --quick
endif()

# The installed CMake package, consumed by a tiny project (style.md §10): every installed
# header included, every exported target linked, the controller driven for a few cycles
# (consumer/run.cmake). The layers the package must give (comma-separated for the command
# line): the install section's list, written out again so that dropping one fails here.
set(_consumer_layers reactive)
if(PATHDEFORM_BUILD_CLI)
  list(APPEND _consumer_layers maps planning sim io app)
endif()
string(REPLACE ";" "," _consumer_layers "${_consumer_layers}")
add_test(NAME install_and_consume COMMAND ${CMAKE_COMMAND}
  -DSOURCE=${CMAKE_SOURCE_DIR} -DBINARY=${CMAKE_BINARY_DIR}
  -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
  -DLAYERS=${_consumer_layers} -DCXX=${CMAKE_CXX_COMPILER}
  -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(install_and_consume PROPERTIES TIMEOUT 600)
