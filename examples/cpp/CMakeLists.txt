# The C++ examples (issue 14): a robot loop around reactive::Controller.
# example_robot_loop: read a pose and a scan, call update, send the inputs (robot_loop.cpp).
add_executable(example_robot_loop robot_loop.cpp)
target_link_libraries(example_robot_loop PRIVATE pathdeform_sim)
target_compile_options(example_robot_loop PRIVATE ${PATHDEFORM_WARNINGS})

if(BUILD_TESTING OR PATHDEFORM_BUILD_TESTS)
  # Exit 0 only when the goal is reached without touching the unmapped box.
  add_test(NAME example_robot_loop COMMAND example_robot_loop)
  set_tests_properties(example_robot_loop PROPERTIES TIMEOUT 120)
endif()
