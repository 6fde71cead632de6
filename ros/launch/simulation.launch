<!-- The controller node and the simulator node on one scenario file, closed loop over ROS
     topics (docs/ros.md). From the checkout, after the build, ros/run-simulation does all of it
     (a private master, the package path, the exit status); by hand:
       ROS_PACKAGE_PATH=$PWD/build/ros:/usr/share roslaunch pathdeform_ros simulation.launch \
         scenario:=examples/depot_unicycle.yaml out:=out/ros_depot
     (or roslaunch ros/launch/simulation.launch ...). Relative paths are taken from the folder
     roslaunch was started in. -->
<launch>
  <!-- Every process on 127.0.0.1: roslaunch would otherwise resolve "localhost", which a
       minimal Debian without /etc/hosts cannot. -->
  <machine name="local" address="127.0.0.1" default="true"/>
  <arg name="scenario"/>
  <arg name="out" default=""/>
  <!-- Record the run's topics into this bag file (empty: no bag). -->
  <arg name="bag" default=""/>
  <!-- roslaunch runs its nodes in ROS_HOME: relative paths from the caller's folder. -->
  <arg name="scenario_file" value="$(eval arg('scenario') if str(arg('scenario')).startswith('/') else optenv('PWD', '.') + '/' + str(arg('scenario')))"/>
  <arg name="out_dir" value="$(eval '' if str(arg('out')) == '' else (str(arg('out')) if str(arg('out')).startswith('/') else optenv('PWD', '.') + '/' + str(arg('out'))))"/>
  <arg name="bag_file" value="$(eval '' if str(arg('bag')) == '' else (str(arg('bag')) if str(arg('bag')).startswith('/') else optenv('PWD', '.') + '/' + str(arg('bag'))))"/>
  <!-- true: the simulated clock waits for each command (reproducible, as fast as the
       controller); false: real time. -->
  <arg name="lockstep" default="true"/>
  <arg name="figures" default="false"/>
  <!-- The controller's pose: odom (one cycle per odometry message) or tf (map -> base_link,
       a cycle every simulation.dt; for real time). -->
  <arg name="pose_source" default="odom"/>
  <!-- Scenario keys laid over the file for both nodes, as YAML, e.g.
       "{simulation: {speed: 0.4}, deformation: {clearance: 0.1}}". -->
  <arg name="overrides" default="{}"/>
  <arg name="rviz" default="false"/>

  <!-- The simulator publishes /clock: every node runs on simulated time. -->
  <param name="/use_sim_time" value="true"/>

  <!-- Either node ending ends the run: the simulator writes its trace on the way out. -->
  <node name="pathdeform" pkg="pathdeform_ros" type="pathdeform_node" output="screen"
        required="true">
    <param name="scenario" value="$(arg scenario_file)"/>
    <param name="pose_source" value="$(arg pose_source)"/>
    <!-- In lockstep each cycle waits for its own scans and joint states: reproducible runs. -->
    <param name="synchronous" value="$(arg lockstep)"/>
    <param name="overrides" type="str" value="$(arg overrides)"/>
  </node>

  <node name="pathdeform_sim" pkg="pathdeform_ros" type="pathdeform_sim_node" output="screen"
        required="true">
    <param name="scenario" value="$(arg scenario_file)"/>
    <param name="out" value="$(arg out_dir)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="overrides" type="str" value="$(arg overrides)"/>
    <param name="figures" value="$(arg figures)"/>
    <!-- The run starts once the controller (with its pose from odom) and rosbag (with a
         bag) listen to /odom. -->
    <!-- rosbag record's subscriber queues (100 messages) overflow at the unpaced lockstep rate
         on a loaded machine: with a bag, at most 150 steps per second of wall time. -->
    <param name="max_step_rate" value="$(eval 150 if arg('bag') != '' else 0)"/>
    <param name="wait_for_subscribers"
           value="$(eval (1 if arg('pose_source') == 'odom' else 0) + (1 if arg('bag') != '' else 0))"/>
  </node>

  <node if="$(eval arg('bag') != '')" name="record" pkg="rosbag" type="record"
        args="--lz4 -O $(arg bag_file) /clock /odom /cmd_vel /scan /scan2 /scan3 /joint_states /tf /tf_static /pathdeform/status /pathdeform/path /pathdeform/configurations"/>

  <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz" args="-d $(dirname)/../rviz/pathdeform.rviz"/>
</launch>
