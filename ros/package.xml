<?xml version="1.0"?>
<!-- The ROS 1 package of pathdeform's nodes. CMake builds them with the rest of the project
     (no catkin workspace) into build/ros/pathdeform_ros/, beside a copy of this file, so that
     roslaunch and rostest find them with ROS_PACKAGE_PATH=build/ros (ros/run-simulation sets it). -->
<package format="2">
  <name>pathdeform_ros</name>
  <version>0.1.0</version>
  <description>Reactive path deformation for nonholonomic mobile robots: the controller node and the simulator node.</description>
  <maintainer email="pathdeform@example.org">pathdeform</maintainer>
  <license>BSD-3-Clause</license>
  <depend>roscpp</depend>
  <depend>tf2_ros</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>std_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <exec_depend>rosbag</exec_depend>
  <test_depend>rostest</test_depend>
</package>
