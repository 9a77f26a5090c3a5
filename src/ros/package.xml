<?xml version="1.0"?>
<!-- Installed as share/rb5/package.xml so that roslaunch finds the nodes in lib/rb5 (docs/ros.md);
     rb5 itself builds with plain CMake, not catkin. -->
<package format="2">
  <name>rb5</name>
  <version>0.1.0</version>
  <description>rb5 exploration on ROS 1: the robot runtime node and the simulator node</description>
  <maintainer email="rb5@localhost">rb5 project</maintainer>
  <license>see the rb5 repository</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>roscpp</depend>
  <depend>tf2_ros</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>std_srvs</depend>
  <depend>rosgraph_msgs</depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
