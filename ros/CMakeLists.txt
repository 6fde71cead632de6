# The ROS 1 nodes (issue 15): built when Debian's ROS 1 is installed (debian-packages.txt),
# with plain CMake. Debian's catkin CMake configs run catkin's Python at configure time (and
# rosbag's pull in ROS 2's pluginlib), so the libraries come from their pkg-config files and
# the message headers are plain headers in /usr/include.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ROS1 QUIET IMPORTED_TARGET roscpp tf2_ros)
set(_ros_headers nav_msgs/OccupancyGrid.h sensor_msgs/LaserScan.h sensor_msgs/JointState.h
  geometry_msgs/Twist.h visualization_msgs/MarkerArray.h diagnostic_msgs/DiagnosticStatus.h
  std_msgs/Float64MultiArray.h rosgraph_msgs/Clock.h)
set(_ros_missing "")
if(ROS1_FOUND)
  foreach(_h IN LISTS _ros_headers)
    string(MAKE_C_IDENTIFIER ${_h} _var)
    find_path(PATHDEFORM_ROS_${_var} ${_h})
    if(NOT PATHDEFORM_ROS_${_var})
      list(APPEND _ros_missing ${_h})
    endif()
  endforeach()
endif()
find_program(PATHDEFORM_ROSTEST rostest)
find_program(PATHDEFORM_ROSLAUNCH roslaunch)
if(NOT ROS1_FOUND OR _ros_missing OR NOT PATHDEFORM_ROSLAUNCH)
  if(PATHDEFORM_BUILD_ROS STREQUAL "ON")
    message(FATAL_ERROR "PATHDEFORM_BUILD_ROS=ON but ROS 1 is incomplete (roscpp/tf2_ros pkg-config: "
      "${ROS1_FOUND}; missing headers: ${_ros_missing}; roslaunch: ${PATHDEFORM_ROSLAUNCH}): install debian-packages.txt")
  endif()
  message(STATUS "pathdeform: ROS 1 not found, the ROS nodes are not built")
  return()
endif()
message(STATUS "pathdeform: building the ROS 1 nodes (ros/)")

# Debian 12's message headers (gencpp before its C++20 fix) name
# `ContainerAllocator::template rebind<T>::other`, which std::allocator<void> no longer has in
# C++20, the standard of pathdeform's headers. The build uses copies of the headers concerned
# with the C++11 spelling, allocator_traits' rebind_alloc<T>, in front of /usr/include.
set(PATHDEFORM_ROS_CXX20_INCLUDE ${CMAKE_BINARY_DIR}/ros/cxx20_include)
set(_patched 0)
foreach(_dir std_msgs sensor_msgs geometry_msgs nav_msgs visualization_msgs diagnostic_msgs
        rosgraph_msgs actionlib_msgs std_srvs tf2_msgs ros)
  file(GLOB _headers /usr/include/${_dir}/*.h)
  foreach(_h IN LISTS _headers)
    file(READ ${_h} _text)
    string(FIND "${_text}" "ContainerAllocator::template rebind<" _at)
    if(_at GREATER -1)
      string(REPLACE "ContainerAllocator::template rebind<" "std::allocator_traits<ContainerAllocator>::template rebind_alloc<" _text "${_text}")
      string(REPLACE ">::other" ">" _text "${_text}")
      # Its neighbours by quoted include are found where they are.
      string(REGEX REPLACE "#include \"([^\"/]+)\"" "#include <${_dir}/\\1>" _text "${_text}")
      string(REGEX REPLACE "#include \"([^\"]+)\"" "#include <\\1>" _text "${_text}")
      get_filename_component(_name ${_h} NAME)
      file(WRITE ${PATHDEFORM_ROS_CXX20_INCLUDE}/${_dir}/${_name} "${_text}")
      math(EXPR _patched "${_patched} + 1")
    endif()
  endforeach()
endforeach()
message(STATUS "pathdeform: ${_patched} ROS message headers respelled for C++20 in ${PATHDEFORM_ROS_CXX20_INCLUDE}")

set(PATHDEFORM_ROS_PACKAGE_DIR ${CMAKE_BINARY_DIR}/ros/pathdeform_ros)
configure_file(package.xml ${PATHDEFORM_ROS_PACKAGE_DIR}/package.xml COPYONLY)
# So that `roslaunch pathdeform_ros simulation.launch` finds them too.
configure_file(launch/simulation.launch ${PATHDEFORM_ROS_PACKAGE_DIR}/launch/simulation.launch COPYONLY)
configure_file(rviz/pathdeform.rviz ${PATHDEFORM_ROS_PACKAGE_DIR}/rviz/pathdeform.rviz COPYONLY)

add_library(pathdeform_ros_conversions STATIC src/conversions.cpp src/parameters.cpp)
target_link_libraries(pathdeform_ros_conversions PUBLIC pathdeform_io PkgConfig::ROS1 PRIVATE yaml-cpp)
target_include_directories(pathdeform_ros_conversions SYSTEM BEFORE PUBLIC ${PATHDEFORM_ROS_CXX20_INCLUDE})
target_include_directories(pathdeform_ros_conversions PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(pathdeform_ros_conversions PRIVATE ${PATHDEFORM_WARNINGS})

add_executable(pathdeform_node src/controller_node.cpp)
target_link_libraries(pathdeform_node PRIVATE pathdeform_ros_conversions pathdeform_app)
add_executable(pathdeform_sim_node src/sim_node.cpp)
target_link_libraries(pathdeform_sim_node PRIVATE pathdeform_ros_conversions pathdeform_app pathdeform_render)
foreach(_t pathdeform_node pathdeform_sim_node)
  target_compile_options(${_t} PRIVATE ${PATHDEFORM_WARNINGS})
  set_target_properties(${_t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PATHDEFORM_ROS_PACKAGE_DIR})
endforeach()

if(PATHDEFORM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  # The gtest node of the rostest (ros/test/pathdeform.test): the conversions, then the two
  # nodes over a real master.
  add_executable(pathdeform_ros_tests test/test_conversions.cpp test/test_nodes.cpp)
  target_link_libraries(pathdeform_ros_tests PRIVATE pathdeform_ros_conversions pathdeform_app GTest::gtest)
  target_compile_definitions(pathdeform_ros_tests PRIVATE PATHDEFORM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(pathdeform_ros_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PATHDEFORM_ROS_PACKAGE_DIR})

  # Every ROS test: Debian's Python first on PATH (ROS's tools need its modules), the package
  # found in the build tree, 127.0.0.1 only, logs and ROS_HOME inside the build tree.
  set(_ros_env
    "PATH=/usr/bin:/bin:$ENV{PATH}"
    "ROS_PACKAGE_PATH=${CMAKE_BINARY_DIR}/ros:/usr/share"
    "ROS_IP=127.0.0.1"
    "ROS_HOME=${CMAKE_BINARY_DIR}/ros/home"
    "PATHDEFORM_BUILD=${CMAKE_BINARY_DIR}")
  if(PATHDEFORM_ROSTEST)
    # rostest starts its own master on a free port; without --text its exit says whether the
    # test passed.
    add_test(NAME ros_rostest COMMAND ${PATHDEFORM_ROSTEST} ${CMAKE_CURRENT_SOURCE_DIR}/test/pathdeform.test
      source_dir:=${CMAKE_SOURCE_DIR})
    set_tests_properties(ros_rostest PROPERTIES ENVIRONMENT "${_ros_env}" TIMEOUT 600)
  endif()
  # Closed loop over real topics: two shipped examples must reach the goal.
  foreach(_example depot_unicycle car_two_obstacles)
    add_test(NAME ros_closed_loop_${_example}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-simulation ${CMAKE_SOURCE_DIR}/examples/${_example}.yaml
        --out ${CMAKE_BINARY_DIR}/ros/out/${_example})
    set_tests_properties(ros_closed_loop_${_example} PROPERTIES ENVIRONMENT "${_ros_env}" TIMEOUT 900)
  endforeach()
  # Bad input to run-simulation and the node: the field named, exit 2.
  add_test(NAME ros_bad_input COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/bad_input_test)
  set_tests_properties(ros_bad_input PROPERTIES ENVIRONMENT "${_ros_env}" TIMEOUT 300)
  # A rosbag of one run, then the replay check: the recorded commands, integrated, give the
  # trace's trajectory; the recorded odometry is its estimate.
  add_test(NAME ros_bag_replay
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/bag_replay_test ${CMAKE_SOURCE_DIR}/examples/depot_unicycle.yaml
      ${CMAKE_BINARY_DIR}/ros/out/bag)
  set_tests_properties(ros_bag_replay PROPERTIES ENVIRONMENT "${_ros_env}" TIMEOUT 900)
endif()
